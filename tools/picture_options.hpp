#pragma once
// The options `compare --heatmap` and `render` share: the view, the width
// of the picture, and the checks on its output name.
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

#include "render/view.hpp"

namespace sspc::tools {

struct PictureOptions {
  std::string view = "top";
  std::uint32_t width = 480;
  bool force = false;

  render::View parsed_view() const;
};

// Adds --view, --width (described by `width_help`) and -f; `min_width` is
// the least the picture can be.
void add_picture_options(CLI::App& sub, PictureOptions& options, std::uint32_t min_width,
                         const std::string& width_help);
// Throws InvalidArgument before any work when `path` cannot take the
// picture, exists and !force, or lacks the .png extension.
void check_picture_output(const std::string& path, bool force);

}  // namespace sspc::tools
