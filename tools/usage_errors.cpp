#include "tools/usage_errors.hpp"

#include <algorithm>
#include <cctype>
#include <vector>

namespace sspc::tools {
namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The subcommand the line names, if the parser got that far.
const CLI::App* active_command(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->parsed()) return sub;
  return nullptr;
}

std::vector<std::string> option_names(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* o : command.get_options()) {
    for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
    for (const std::string& n : o->get_snames()) names.push_back("-" + n);
  }
  return names;
}

std::vector<std::string> command_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
  return names;
}

// The first argument that is neither a known option of `command` nor a
// value: what the parser did not expect.
std::string suggestion_for(const CLI::App& app, const CLI::App* command, int argc, const char* const* argv) {
  if (command == nullptr) {
    for (int i = 1; i < argc; ++i)
      if (argv[i][0] != '-') {
        const std::string near = nearest_name(argv[i], command_names(app));
        return near.empty() ? "" : "unknown command '" + std::string(argv[i]) + "': did you mean '" + near + "'?";
      }
    return "";
  }
  const std::vector<std::string> known = option_names(*command);
  for (int i = 1; i < argc; ++i) {
    std::string typed = argv[i];
    if (typed.size() < 2 || typed[0] != '-' || typed == "--") continue;
    typed = typed.substr(0, typed.find('='));
    if (std::find(known.begin(), known.end(), typed) != known.end()) continue;
    if (typed.size() > 1 && std::isdigit(static_cast<unsigned char>(typed[1]))) continue;  // a negative number
    const std::string near = nearest_name(typed, known);
    if (!near.empty()) return "unknown option " + typed + ": did you mean " + near + "?";
  }
  return "";
}

}  // namespace

std::string nearest_name(const std::string& typed, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = 3;
  for (const std::string& k : known) {
    const std::size_t d = edit_distance(typed, k);
    if (d < best_distance && 2 * d < typed.size()) {
      best = k;
      best_distance = d;
    }
  }
  return best;
}

std::string usage_error_message(const CLI::App& app, const CLI::ParseError& error, int argc, const char* const* argv) {
  const CLI::App* command = active_command(app);
  std::string message = "sspc: error: ";
  const std::string suggestion = suggestion_for(app, command, argc, argv);
  message += suggestion.empty() ? std::string(error.what()) : suggestion;
  message += "\nRun 'sspc" + (command ? " " + command->get_name() : std::string()) + " --help' for the options.\n";
  return message;
}

}  // namespace sspc::tools
