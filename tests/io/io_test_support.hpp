#pragma once
// Shared by the io tests: scratch directories, whole-file reads and writes,
// a deterministic generator and an assertion on sspc::Error codes.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "io/byte_order.hpp"

#include "error/error.hpp"
#include "tests/error_test_support.hpp"

namespace sspc::io::test {

// A fresh directory, removed with everything in it at scope exit.
class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : path_(std::filesystem::temp_directory_path() /
              ("sspc-io-" + tag + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  // Names of the entries in the directory, sorted.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_)) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

inline std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

inline std::vector<std::uint8_t> to_bytes(std::string_view text) {
  return {text.begin(), text.end()};
}

// Builds a PLY body value by value in the chosen byte order.
class PlyBody {
 public:
  explicit PlyBody(bool big) : big_(big) {}
  template <class T>
  PlyBody& put(T value) {
    std::uint8_t b[sizeof(T)];
    if (big_) {
      store<T, true>(b, value);
    } else {
      store<T, false>(b, value);
    }
    bytes_.insert(bytes_.end(), b, b + sizeof(T));
    return *this;
  }
  // The header's bytes, then the body's.
  std::vector<std::uint8_t> after(const std::string& header) const {
    std::vector<std::uint8_t> all = to_bytes(header);
    all.insert(all.end(), bytes_.begin(), bytes_.end());
    return all;
  }

 private:
  bool big_;
  std::vector<std::uint8_t> bytes_;
};

// splitmix64: the same sequence on every platform.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

using sspc::test::require_error;

}  // namespace sspc::io::test
