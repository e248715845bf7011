#pragma once
// What an output name stands for, decided before anything is written. A
// regular file (or no file yet) is written beside itself and renamed onto
// it (io::AtomicFile); a name that reaches a symbolic link is followed to
// the file the link names, so the link stays and its target is replaced.
// Anything else that can take bytes in order (stdout, a pipe, a FIFO, a
// character device such as /dev/null or a terminal) is a stream: it is
// opened and written through, never unlinked or renamed over, whatever -f
// says.
//
// "-" is stdout. So is "-.EXT" (".las", ".laz", ".xyz", ...): the name
// the command line gives the io layer for stdout in a chosen point format,
// since the writers take their format from the name's extension. A user's
// file literally called "-.las" is handed down as "./-.las"
// (user_output_name).
#include <string>

namespace sspc::io {

enum class OutputKind {
  file,    // a regular file, or nothing yet: written under a temporary name, then renamed
  stream,  // written through in order: stdout, pipes, FIFOs, character devices
};

struct OutputTarget {
  OutputKind kind = OutputKind::file;
  // file: where the output gets its name (symbolic links followed);
  // stream: what to open for writing (empty when `descriptor` is set).
  std::string path;
  int descriptor = -1;  // stream: an open descriptor to write to (stdout, /dev/fd/N)
  bool exists = false;  // file: a regular file is there now (-f replaces it)
  bool terminal = false;  // stream: a descriptor open on a terminal
};

// Throws InvalidArgument naming `name` for what cannot take an output: a
// directory, a block device (a disk, written through by dd, not by sspc),
// a socket, a loop of symbolic links.
OutputTarget resolve_output(const std::string& name);

// "-" or "-.EXT": stdout.
bool is_stdout_name(const std::string& name);
// The io name for stdout with the format of `extension` (".las"), or "-".
std::string stdout_name(const std::string& extension = "");
// A name as the user typed it, made safe to hand to the io layer: "-.las"
// becomes "./-.las" (a file), since "-.las" means stdout there.
std::string user_output_name(const std::string& typed);
// How messages call an output: "stdout" for the stdout names.
std::string output_label(const std::string& name);

}  // namespace sspc::io
