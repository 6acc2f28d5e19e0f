#include "core/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace staygo::settings {

bool Entry::used_by(std::string_view command) const {
  return std::find(commands.begin(), commands.end(), command) != commands.end();
}

Registry& Registry::add(Entry entry) {
  if (find(entry.qualified()))
    throw std::logic_error("settings registry: " + entry.qualified() + " is declared twice");
  entries_.push_back(std::move(entry));
  return *this;
}

Registry& Registry::use(std::string_view qualified, const std::string& command) {
  for (auto& e : entries_) {
    if (e.qualified() != qualified) continue;
    if (!e.used_by(command)) e.commands.push_back(command);
    return *this;
  }
  throw std::logic_error("settings registry: no setting " + std::string(qualified));
}

Registry& Registry::unuse(std::string_view qualified, std::string_view command) {
  for (auto& e : entries_) {
    if (e.qualified() != qualified) continue;
    std::erase(e.commands, std::string(command));
    return *this;
  }
  throw std::logic_error("settings registry: no setting " + std::string(qualified));
}

const Entry* Registry::find(std::string_view qualified) const {
  for (const auto& e : entries_)
    if (e.qualified() == qualified) return &e;
  return nullptr;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  out.reserve(entries_.size());
  for (const auto& e : entries_) out.push_back(e.qualified());
  return out;
}

std::vector<const Entry*> Registry::used_by(std::string_view command) const {
  std::vector<const Entry*> out;
  for (const auto& e : entries_)
    if (e.used_by(command)) out.push_back(&e);
  return out;
}

Expected<const Entry*> Registry::lookup(std::string_view qualified,
                                        std::string_view command) const {
  const auto* e = find(qualified);
  if (!e) {
    std::vector<std::string> candidates;
    for (const auto& entry : entries_)
      if (command.empty() || entry.used_by(command)) candidates.push_back(entry.qualified());
    // A bare name ("WPNAV_SPEED", "proc_time_s"): the setting of that name, if one has it.
    std::string hint = did_you_mean(qualified, candidates);
    if (hint.empty()) {
      for (const auto& entry : entries_)
        if (entry.info.name == qualified && (command.empty() || entry.used_by(command)))
          hint = fmt::format(" (did you mean '{}'?)", entry.qualified());
    }
    return Error{
        ErrorCode::invalid_input,
        fmt::format("unknown setting '{}'{} (staygo settings lists them)", qualified, hint)};
  }
  if (!command.empty() && !e->used_by(command))
    return Error{ErrorCode::invalid_input,
                 fmt::format("{} does not use the setting '{}' (staygo settings lists each "
                             "setting's commands)",
                             command, qualified)};
  return e;
}

Expected<std::pair<std::string, std::string>> parse_assignment(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0)
    return Error{ErrorCode::invalid_input, fmt::format("'{}': expected NAME=VALUE", text)};
  return std::pair<std::string, std::string>{std::string(text.substr(0, eq)),
                                             std::string(text.substr(eq + 1))};
}

Bindings& Bindings::add(Binding binding) {
  bindings_.push_back(std::move(binding));
  return *this;
}

std::pair<const Binding*, std::string> Bindings::find(std::string_view qualified) const {
  for (const auto& b : bindings_) {
    const auto& s = b.section();
    if (qualified.size() <= s.size() + 1 || !qualified.starts_with(s) || qualified[s.size()] != '.')
      continue;
    std::string name(qualified.substr(s.size() + 1));
    if (b.find(name)) return {&b, std::move(name)};
  }
  return {nullptr, {}};
}

Status Bindings::set(std::string_view qualified, const Value& value) const {
  const auto [binding, name] = find(qualified);
  if (!binding) throw std::logic_error("settings: " + std::string(qualified) + " is not bound");
  if (auto ok = binding->set(name, value); !ok) return ok.error().prefixed(std::string(qualified));
  return Ok{};
}

Status Bindings::check(std::string_view qualified, const Value& value) const {
  const auto [binding, name] = find(qualified);
  if (!binding) throw std::logic_error("settings: " + std::string(qualified) + " is not bound");
  if (auto ok = binding->check(name, value); !ok)
    return ok.error().prefixed(std::string(qualified));
  return Ok{};
}

std::optional<std::string> Bindings::text(std::string_view qualified) const {
  const auto [binding, name] = find(qualified);
  if (!binding) return std::nullopt;
  return binding->text(name);
}

}  // namespace staygo::settings
