#pragma once
// Each `sspc` subcommand lives in its own file and registers itself here:
// it adds its options to a CLI11 subcommand and returns the function that runs
// it once the command line has been parsed. The function returns the exit
// status (0 ok, 3 verification failed); errors are thrown as sspc::Error and
// mapped to exit statuses by main.
#include <cstdio>
#include <functional>

#include <CLI/CLI.hpp>

#include "error/error.hpp"

namespace sspc::tools {

// 2 for a usage error, 1 for every other failure (the README's table).
inline int exit_status_for(ErrorCode code) { return code == ErrorCode::InvalidArgument ? 2 : 1; }

// An error that every rank of an MPI job holds (MpiSession::agree): rank 0
// says it, then every rank waits for the others before it exits, since the
// launcher ends the whole job at the first non-zero exit and would cut
// rank 0 off before its message. Returns the exit status.
template <class Session>
int end_job_with_error(const Session& session, const Error& e) {
  if (session.rank() == 0) {
    std::fprintf(stderr, "sspc: error: %s\n", e.what());
    std::fflush(stderr);
  }
  session.wait_for_all();
  return exit_status_for(e.code());
}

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
