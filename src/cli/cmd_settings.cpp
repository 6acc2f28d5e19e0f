// staygo settings: the settings registry (cli/settings_registry.hpp), every setting once with
// its qualified name, section, unit, range, default, description and the commands using it.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/settings_registry.hpp"

namespace staygo::cli {
namespace {

struct SettingsCommand {
  bool json = false;
  std::string command;  // only the settings this command uses
};

int run_settings(const SettingsCommand& o) {
  const auto& registry = settings_registry();
  if (!o.command.empty()) {
    bool known = false;
    std::vector<std::string> names;
    for (const auto& c : command_table()) {
      names.push_back(c.name);
      known = known || c.name == o.command;
    }
    if (!known)
      return input_error(fmt::format("--command: unknown command '{}'{}", o.command,
                                     settings::did_you_mean(o.command, names)));
  }
  nlohmann::json out = nlohmann::json::array();
  for (const auto& e : registry.entries()) {
    if (!o.command.empty() && !e.used_by(o.command)) continue;
    const auto paper = paper_value(e);
    if (o.json) {
      nlohmann::json j{{"name", e.qualified()},
                       {"section", e.section},
                       {"unit", e.info.unit},
                       {"range", e.info.range_text()},
                       {"default", e.info.default_text},
                       {"description", e.info.description},
                       {"option", e.info.option},
                       {"commands", e.commands}};
      if (paper) j["paper"] = *paper;
      out.push_back(std::move(j));
      continue;
    }
    fmt::print("{}  [{}; default {}{}]{}\n    {}; used by {}\n", e.qualified(), e.info.range_text(),
               e.info.default_text.empty() ? "''" : e.info.default_text,
               paper ? fmt::format(", paper setup {}", *paper) : std::string(),
               e.info.option.empty() ? "" : "  " + e.info.option, e.info.description,
               e.commands.empty() ? std::string("no command")
                                  : fmt::format("{}", fmt::join(e.commands, ", ")));
  }
  if (o.json) std::cout << out.dump(2) << "\n";
  return 0;
}

const Registration registration{
    "settings",
    "List every setting: qualified name, section, unit, range, default, description and the "
    "commands that take it (--set NAME=VALUE)",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<SettingsCommand>();
      app.add_flag("--json", o->json, "Print a JSON array of the settings instead of text");
      app.add_option("--command", o->command, "Only the settings this command uses");
      return [o] { return run_settings(*o); };
    },
    15};

}  // namespace
}  // namespace staygo::cli
