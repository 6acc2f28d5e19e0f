#include "cli/settings_options.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace staygo::cli {

void CommandSettings::add_to(CLI::App& app, const std::vector<std::string>& without,
                             bool only_bound) {
  const auto used = registry_->used_by(command_);
  for (const auto* entry : used) {
    const auto qualified = entry->qualified();
    const auto [binding, name] = bindings_.find(qualified);
    if (!binding && only_bound) continue;
    if (!binding)
      throw std::logic_error(
          fmt::format("{}: the registry's setting {} is not bound", command_, qualified));
    if (entry->info.option.empty() ||
        std::find(without.begin(), without.end(), qualified) != without.end())
      continue;
    settings::Info shown = entry->info;
    shown.default_text = binding->text(name).value_or("");
    const std::string option_name = entry->info.option;
    auto* opt = app.add_option_function<std::string>(
        option_name,
        [this, qualified, option_name](const std::string& text) {
          if (auto ok = bindings_.set(qualified, settings::Value(text)); !ok)
            throw CLI::ValidationError(option_name,
                                       ok.error().message.substr(qualified.size() + 2));
          assignments_.emplace_back(qualified, text);
        },
        shown.help());
    opt->type_name(entry->info.kind == settings::Kind::choice ? "CHOICE"
                   : entry->info.kind == settings::Kind::text ? "TEXT"
                                                              : "VALUE");
    options_.emplace_back(qualified, opt);
  }
  app.add_option_function<std::vector<std::string>>(
         "--set",
         [this](const std::vector<std::string>& items) {
           for (const auto& item : items) {
             auto assignment = settings::parse_assignment(item);
             if (!assignment) throw CLI::ValidationError("--set", assignment.error().message);
             const auto& [qualified, text] = *assignment;
             auto entry = registry_->lookup(qualified, command_);
             if (!entry) throw CLI::ValidationError("--set", entry.error().message);
             if (!bindings_.find(qualified).first)  // a partial option set (the Python module)
               throw CLI::ValidationError("--set", qualified + ": not settable here");
             if (auto ok = bindings_.set(qualified, settings::Value(text)); !ok)
               throw CLI::ValidationError("--set", ok.error().message);
             assignments_.emplace_back(qualified, text);
           }
         },
         fmt::format("Set a setting by its qualified name, e.g. mission.proc_time_s=5 "
                     "(repeatable; staygo settings lists the {} settings {} uses)",
                     used.size(), command_))
      ->type_name("NAME=VALUE")
      ->take_all();
}

bool CommandSettings::given(std::string_view qualified) const {
  return std::any_of(assignments_.begin(), assignments_.end(),
                     [&](const auto& a) { return a.first == qualified; });
}

CLI::Option* CommandSettings::option(std::string_view qualified) const {
  for (const auto& [name, opt] : options_)
    if (name == qualified) return opt;
  return nullptr;
}

Status CommandSettings::replay(const settings::Bindings& other) const {
  for (const auto& [qualified, text] : assignments_)
    if (auto ok = other.set(qualified, settings::Value(text)); !ok) return ok;
  return Ok{};
}

}  // namespace staygo::cli
