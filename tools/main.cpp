// sspc: self-similarity point cloud compression, command line.
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <utility>
#include <vector>

#include "error/error.hpp"
#include "sspc/process.hpp"
#include "tools/command.hpp"
#include "tools/interrupt_cleanup.hpp"
#include "tools/usage_errors.hpp"

int main(int argc, char** argv) {
  sspc::tools::remove_temporaries_on_interrupt();
  sspc::tune_process_allocator();
  // Named, so usage lines say "sspc" rather than the path it was run by.
  CLI::App app{"sspc: compress dense 3D point clouds by the self-similarity of their surfaces", "sspc"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "sspc 0.1.0");
  std::vector<std::pair<CLI::App*, sspc::tools::CommandRunner>> commands;
  auto add = [&](sspc::tools::CommandRunner (*adder)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    sspc::tools::CommandRunner runner = adder(app);
    commands.emplace_back(app.get_subcommands({})[before], std::move(runner));
  };
  add(sspc::tools::add_compress_command);
  add(sspc::tools::add_decompress_command);
  add(sspc::tools::add_convert_command);
  add(sspc::tools::add_compare_command);
  add(sspc::tools::add_info_command);
  add(sspc::tools::add_verify_command);
  add(sspc::tools::add_synth_command);
  add(sspc::tools::add_demo_command);
  add(sspc::tools::add_render_command);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with status 0; every real usage
    // error exits 2 whatever CLI11's own numbering.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fputs(sspc::tools::usage_error_message(app, e, argc, argv).c_str(), stderr);
    return 2;
  }
  try {
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
  } catch (const sspc::Error& e) {
    std::fprintf(stderr, "sspc: error: %s\n", e.what());
    return sspc::tools::exit_status_for(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sspc: internal error: %s\n", e.what());
    return 1;
  }
  return 2;
}
