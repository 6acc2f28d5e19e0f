#include <fmt/core.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "core/text.hpp"

namespace staygo::cli {

std::vector<CommandInfo>& command_table() {
  static std::vector<CommandInfo> table;
  return table;
}

int input_error(const std::string& message) {
  fmt::print(stderr, "staygo: {}\n", message);
  return 2;
}

int store_error(const staygo::Error& error) {
  fmt::print(stderr, "staygo: {}\n", error.message);
  return 2;
}

}  // namespace staygo::cli

int main(int argc, char** argv) {
  using namespace staygo::cli;
  CLI::App app{
      "staygo: should a drone stay or go at each point of interest? "
      "Simulate, learn and fly the decision (DCOSS-IoT 2024)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "staygo 0.1.0");
  auto table = command_table();
  std::stable_sort(table.begin(), table.end(),
                   [](const CommandInfo& a, const CommandInfo& b) { return a.order < b.order; });
  std::map<CLI::App*, Runner> runners;
  for (auto& command : table) {
    auto* sub = app.add_subcommand(command.name, command.description);
    runners[sub] = command.setup(*sub);
  }
  // A misspelt command: CLI11 would only say "A subcommand is required".
  if (argc >= 2 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const auto& command : table) names.push_back(command.name);
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      const auto close = staygo::closest_name(argv[1], names);
      return input_error(fmt::format("unknown command '{}'{} (staygo --help lists them)",
                                     staygo::quote_value(argv[1]),
                                     close ? fmt::format(" (did you mean '{}'?)", *close) : ""));
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Bad options are bad input: one line, exit status 2.
    fmt::print(stderr, "staygo: {}\n", e.what());
    if (e.get_exit_code() == 0) return 0;
    return 2;
  }
  for (auto& [sub, run] : runners) {
    if (sub->parsed()) {
      // An empty value ("--params ''", "--worlds a,,b") is never meant: CLI11 takes it, and an
      // empty file name would read as "not given".
      for (const CLI::Option* option : sub->get_options()) {
        if (option->count() == 0 || option->get_type_size() == 0) continue;
        for (const auto& value : option->results())
          if (staygo::trim(value).empty())
            return input_error(fmt::format("{}: an empty value", option->get_name()));
      }
      try {
        return run();
      } catch (const std::exception& e) {
        fmt::print(stderr, "staygo: {}\n", e.what());
        return 1;
      }
    }
  }
  return 2;
}
