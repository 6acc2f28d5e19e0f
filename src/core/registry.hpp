#pragma once
// The settings registry: every setting staygo has, each once, under a qualified name
// "section.name" (`mission.proc_time_s`, `flight.WPNAV_SPEED`, `policy.memory`,
// `fly.link_timeout_s`), with its declaration (settings.hpp: unit, range, default,
// description) and the commands that use it. `staygo settings` lists it; every command takes
// `--set NAME=VALUE` for each setting it uses, and its named options (`--proc-time`) are the
// declarations' own. The application layer (src/app) fills it from the modules' schemas.
//
// A command holds its settings in its own structs; a Binding ties one section to the struct
// that holds it, so the registry sets a value by qualified name without knowing the struct.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/expected.hpp"
#include "core/settings.hpp"

namespace staygo::settings {

// One setting of the registry.
struct Entry {
  std::string section;                // "mission", "flight", "policy", "fly", ...
  Info info;                          // its declaration; info.name is the name in its section
  std::vector<std::string> commands;  // the commands that use it, in the CLI's order
  // "mission.proc_time_s".
  std::string qualified() const { return section + "." + info.name; }
  bool used_by(std::string_view command) const;
};

class Registry {
 public:
  // Adds every setting of `schema` under `section`, used by `commands`.
  template <typename S>
  Registry& add(std::string section, const Schema<S>& schema, std::vector<std::string> commands) {
    for (const auto& field : schema.fields()) add(Entry{section, field.info, commands});
    return *this;
  }
  // One setting; a second with the same qualified name is a bug (std::logic_error).
  Registry& add(Entry entry);
  // Adds `command` to the commands of `qualified` (std::logic_error if unknown).
  Registry& use(std::string_view qualified, const std::string& command);
  // Removes `command` from the commands of `qualified` (a command that uses a section but one).
  Registry& unuse(std::string_view qualified, std::string_view command);

  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* find(std::string_view qualified) const;
  // The entry, or "unknown setting 'flight.WPNAV_SPED' (did you mean 'flight.WPNAV_SPEED'?)".
  // With `command`: also refused when the command does not use it ("simulate does not use
  // 'fly.sysid' (staygo settings lists each setting's commands)").
  Expected<const Entry*> lookup(std::string_view qualified, std::string_view command = {}) const;
  // The qualified names of every setting, in the registry's order.
  std::vector<std::string> names() const;
  std::vector<const Entry*> used_by(std::string_view command) const;

 private:
  std::vector<Entry> entries_;
};

// "NAME=VALUE" (the first '=' splits; VALUE may be empty, which the declaration refuses).
// Error: "expected NAME=VALUE".
Expected<std::pair<std::string, std::string>> parse_assignment(std::string_view text);

// One section of a command's settings bound to the struct that holds them: set and read by
// the name in the section. A Binding refers to its schema and target, which must outlive it.
class Binding {
 public:
  template <typename S>
  Binding(std::string section, const Schema<S>& schema, S& target)
      : section_(std::move(section)),
        find_([&schema](std::string_view name) -> const Info* {
          const auto* f = schema.find(name);
          return f ? &f->info : nullptr;
        }),
        set_([&schema, &target](std::string_view name, const Value& value) {
          return schema.set(target, name, value);
        }),
        check_([&schema, &target](std::string_view name, const Value& value) {
          S scratch = target;
          return schema.set(scratch, name, value);
        }),
        text_([&schema, &target](std::string_view name) { return schema.text(target, name); }) {}

  const std::string& section() const { return section_; }
  const Info* find(std::string_view name) const { return find_(name); }
  // Sets the target's setting; errors are the declaration's, without a location.
  Status set(std::string_view name, const Value& value) const { return set_(name, value); }
  // What set() would say, on a copy of the target (the target unchanged).
  Status check(std::string_view name, const Value& value) const { return check_(name, value); }
  std::optional<std::string> text(std::string_view name) const { return text_(name); }

 private:
  std::string section_;
  std::function<const Info*(std::string_view)> find_;
  std::function<Status(std::string_view, const Value&)> set_;
  std::function<Status(std::string_view, const Value&)> check_;
  std::function<std::optional<std::string>(std::string_view)> text_;
};

// A command's settings: its bindings (a section may be held by several structs, each with its
// own names: flight's profile in the setup, its parameter file in the command's options).
// set() by qualified name, the error naming the setting: "flight.WPNAV_SPEED: 'fast' is not a
// number".
class Bindings {
 public:
  Bindings& add(Binding binding);
  // The binding holding `qualified` and its name in the section, or nullptr.
  std::pair<const Binding*, std::string> find(std::string_view qualified) const;
  Status set(std::string_view qualified, const Value& value) const;
  Status check(std::string_view qualified, const Value& value) const;
  std::optional<std::string> text(std::string_view qualified) const;
  const std::vector<Binding>& all() const { return bindings_; }

 private:
  std::vector<Binding> bindings_;
};

}  // namespace staygo::settings
