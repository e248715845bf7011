#pragma once
// Checks done before any output is written, so that a refused run leaves the
// user's files as they were. Only a regular file is ever replaced (with -f);
// stdout, pipes, FIFOs and devices are written through and need no -f
// (io/output_target.hpp).
#include <string>

namespace sspc::tools {

// Throws InvalidArgument naming `output` when it is a regular file that
// exists and !force (through a symbolic link: the file the link names),
// when it cannot take an output (a directory, a block device), or when it
// is a terminal, `binary` bytes would go to it, and !force.
void check_output(const std::string& output, bool force, bool binary);
// Throws InvalidArgument when `output` is the file `input` (or a link to it).
void check_not_input(const std::string& input, const std::string& output);
// Both, for one input and binary bytes.
void check_output_path(const std::string& input, const std::string& output, bool force);

// "sspc: warning: ..." on stderr when `output` is a file whose extension is
// not .sspc, since a container is written there (`-o oops.ply`).
void warn_unless_container_name(const std::string& output);

}  // namespace sspc::tools
