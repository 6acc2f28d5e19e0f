#pragma once
// The TOML text of the built-in worlds (config/worlds/*.toml, compiled in).
#include <optional>
#include <string>
#include <string_view>

namespace staygo::world {

struct BuiltinWorldText {
  std::string_view source;  // the file it was compiled from, for error messages
  std::string_view toml;
};

// A built-in world's text by name ("stable", "changing", "flip7", ...); nullopt for any other.
std::optional<BuiltinWorldText> builtin_world_text(const std::string& name);

}  // namespace staygo::world
