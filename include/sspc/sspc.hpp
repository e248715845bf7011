#pragma once
// The sspc library: compress point clouds by the self-similarity of their
// surfaces, decode them whole or by region. docs/library.md describes it.
#include "sspc/compress.hpp"
#include "sspc/container.hpp"
#include "sspc/decompress.hpp"
#include "sspc/error.hpp"
#include "sspc/points.hpp"
#include "sspc/process.hpp"
#include "sspc/progress.hpp"

namespace sspc {

// The library's version, "major.minor.patch".
const char* version();

}  // namespace sspc
