#include "tools/picture_options.hpp"

#include "error/error.hpp"
#include "render/heatmap_picture.hpp"
#include "tools/output_guard.hpp"

namespace sspc::tools {

render::View PictureOptions::parsed_view() const {
  if (const auto v = render::view_named(view)) return *v;
  throw Error(ErrorCode::InvalidArgument, "--view must be top, front or side, got '" + view + "'");
}

void add_picture_options(CLI::App& sub, PictureOptions& options, std::uint32_t min_width,
                         const std::string& width_help) {
  sub.add_option("--view", options.view, "View: top (down -z), front (along +y) or side (along +x)")
      ->check(CLI::IsMember({"top", "front", "side"}))
      ->capture_default_str();
  sub.add_option("--width", options.width, width_help)
      ->check(CLI::Range(min_width, render::kMaxPictureWidth))
      ->capture_default_str();
  sub.add_flag("-f,--force", options.force, "Replace an existing picture");
}

void check_picture_output(const std::string& path, bool force) {
  const std::string suffix = ".png";
  if (path.size() <= suffix.size() || path.compare(path.size() - suffix.size(), suffix.size(), suffix) != 0)
    throw Error(ErrorCode::InvalidArgument, path + ": a picture is written as PNG; name it *.png");
  check_output(path, force, /*binary=*/true);
}

}  // namespace sspc::tools
