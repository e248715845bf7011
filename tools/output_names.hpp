#pragma once
// The output name a command writes to, from what the user typed: -o, -c
// (stdout), --format, or nothing, in which case it is derived from the
// input as gzip and zstd do (scan.ply -> scan.sspc, scan.sspc -> scan.ply),
// and stdout when the input is stdin. The names returned are the io
// layer's: "-" or "-.las" for stdout (io/output_target.hpp).
#include <string>
#include <vector>

namespace sspc::tools {

// compress: "-" with `to_stdout`; `typed` (-o) when given; else the one
// input with its extension replaced by .sspc, or stdout for the input "-".
// Throws InvalidArgument when there is no one input to name it after
// (several files, a directory, an @list, a pipe).
std::string container_output_name(const std::string& typed, bool to_stdout,
                                  const std::vector<std::string>& inputs);

// decompress and convert. `format` (--format: ply, las, laz, pcd, xyz,
// csv; may be empty) picks stdout's format and a derived name's extension;
// with a file name it must agree with the extension. With nothing typed:
// stdout for the input "-", else `input` without its .sspc extension,
// with the format's (.ply by default). Throws InvalidArgument.
std::string point_output_name(const std::string& typed, bool to_stdout, const std::string& format,
                              const std::string& input);

// Whether points in the format of the io name `output` are binary (all
// but XYZ text), for the refusal to write them to a terminal.
bool binary_points(const std::string& output);

}  // namespace sspc::tools
