#pragma once
// A TOML node as the value the settings model checks (core/settings.hpp): the setup TOML's
// reader and a sweep's grid file read values alike.
#include <toml++/toml.h>

#include <optional>

#include "core/settings.hpp"

namespace staygo::app {

// An integer, float, string, boolean or an array of them; nullopt for a table, a date or a
// time (not a value).
std::optional<settings::Value> setting_value(const toml::node& node);

}  // namespace staygo::app
