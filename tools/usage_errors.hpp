#pragma once
// What a command line the parser refused gets on stderr: one
// "sspc: error: ..." line naming the cause, a suggestion when a command or
// option name is a near miss of a real one, and where to find the help.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sspc::tools {

std::string usage_error_message(const CLI::App& app, const CLI::ParseError& error, int argc, const char* const* argv);

// The known name nearest to `typed` within an edit distance of 2 (and under
// half its length), or empty.
std::string nearest_name(const std::string& typed, const std::vector<std::string>& known);

}  // namespace sspc::tools
