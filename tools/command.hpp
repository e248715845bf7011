#pragma once
// Each `sspc` subcommand lives in its own file and registers itself here:
// it adds its options to a CLI11 subcommand and returns the function that runs
// it once the command line has been parsed. The function returns the exit
// status (0 ok, 3 verification failed); errors are thrown as sspc::Error and
// mapped to exit statuses by main.
#include <functional>

#include <CLI/CLI.hpp>

namespace sspc::tools {

using CommandRunner = std::function<int()>;

CommandRunner add_compress_command(CLI::App& app);
CommandRunner add_decompress_command(CLI::App& app);
CommandRunner add_convert_command(CLI::App& app);
CommandRunner add_compare_command(CLI::App& app);
CommandRunner add_info_command(CLI::App& app);
CommandRunner add_verify_command(CLI::App& app);
CommandRunner add_synth_command(CLI::App& app);
CommandRunner add_demo_command(CLI::App& app);
CommandRunner add_render_command(CLI::App& app);

}  // namespace sspc::tools
