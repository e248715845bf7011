// `sspc render FILE.sspc -o preview.png [--view top|front|side] [--spacing S]
// [--width W] [-T N] [-f]`: a shaded preview straight from the container.
// The tiles are decoded coarsely, at about one point per pixel (the pixel
// size is the default spacing), and drawn into a z-buffer as they come, so
// a city of tens of millions of points never sits in memory.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "io/container_reader.hpp"
#include "io/png_image.hpp"
#include "render/depth_raster.hpp"
#include "render/preview_picture.hpp"
#include "streaming/decompressor.hpp"
#include "tools/command.hpp"
#include "tools/output_guard.hpp"
#include "tools/picture_options.hpp"
#include "tools/raster_point_writer.hpp"

namespace sspc::tools {

namespace {

constexpr std::uint32_t kMinRenderWidth = 16;

struct RenderArgs {
  std::string input, output;
  PictureOptions picture;
  double spacing = 0;
  CLI::Option* spacing_opt = nullptr;
  int threads = 0;
  bool quiet = false;
};

render::Box3 file_box(const std::string& input) {
  const io::ContainerReader reader = io::ContainerReader::open_file(input);
  return {reader.header().bbox_min, reader.header().bbox_max};
}

int run_render(const RenderArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  check_picture_output(a.output, a.picture.force);
  check_not_input(a.input, a.output);
  const render::View view = a.picture.parsed_view();
  const std::optional<double> given =
      a.spacing_opt->count() > 0 ? streaming::checked_density(a.spacing, std::nullopt).spacing : std::nullopt;
  const render::Box3 box = file_box(a.input);
  const render::PlotFrame frame(view, box, a.picture.width, 2 * a.picture.width);
  const double spacing = given.value_or(frame.pixel_size());

  render::DepthRaster raster(frame);
  streaming::DecompressOptions job;
  job.input = a.input;
  job.output = a.output;
  job.threads = a.threads;
  // One lattice step everywhere: the splats are sized by it.
  job.density.points_per_unit_area = 1 / (spacing * spacing);
  job.attributes = std::vector<std::string>{};  // geometry only
  const int splat = render::splat_for_spacing(spacing, frame.pixel_size());
  job.open_writer = [&](const io::PointWriterOptions&) -> std::unique_ptr<io::PointWriter> {
    return std::make_unique<RasterPointWriter>(raster, box.min[2], box.max[2] - box.min[2], splat,
                                               a.input + " (drawn)");
  };
  const streaming::DecompressionReport report = streaming::decompress_file(job);
  io::write_png(render::draw_preview(raster), a.output);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!a.quiet)
    std::fprintf(stderr, "sspc: %s: %llu points decoded at spacing %.4g into %u x %u pixels (%s view), %.2f s\n",
                 a.output.c_str(), static_cast<unsigned long long>(report.points_out), spacing, frame.width(),
                 frame.height(), render::view_name(view), seconds);
  return 0;
}

}  // namespace

CommandRunner add_render_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("render", "Shaded PNG preview of a .sspc container, decoded coarsely");
  auto a = std::make_shared<RenderArgs>();
  sub->add_option("FILE", a->input, "Container (.sspc)")->required();
  sub->add_option("-o,--output", a->output, "Picture to write (.png)")->required();
  add_picture_options(*sub, a->picture, kMinRenderWidth,
                      "Largest picture width in pixels (a view taller than wide is narrower; "
                      "the height is at most twice this)");
  a->spacing_opt = sub->add_option(
      "--spacing", a->spacing, "Decode step in file units (default: the pixel size, about a point per pixel)");
  sub->add_option("-T,--threads", a->threads, "Worker threads (default 0: all cores)")->check(CLI::Range(0, 4096));
  sub->add_flag("-q,--quiet", a->quiet, "No summary line");
  return [a] { return run_render(*a); };
}

}  // namespace sspc::tools
