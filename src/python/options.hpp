#pragma once
// The one place where Python keyword arguments become staygo options: each keyword is the
// command-line option of the same name (proc_time= is --proc-time), set through the same
// CLI11 declarations the staygo command uses (src/cli: setup_options, policy_options,
// missions), so defaults, checks and messages are the CLI's. Those options are generated from
// the settings model's declarations (core/settings.hpp, cli/settings_options.hpp): a keyword
// such as proc_time= is checked by the declaration of [mission] proc_time_s, with the words
// the setup TOML, the CLI and the experience store use for the same bad value.
#include <pybind11/pybind11.h>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/expected.hpp"

namespace staygo::python {

// Sets the options declared on `app` from `options` (keyword -> value; None is left out).
// Raises ValueError naming the keyword for an unknown keyword or a value the option refuses.
void apply_options(CLI::App& app, const pybind11::dict& options, const std::string& what);

// The keyword names of app's options ("--proc-time" is proc_time), without --help.
std::vector<std::string> keyword_names(const CLI::App& app);

// Raises the Python exception for a staygo error, with its message: FileNotFoundError for a
// file that cannot be opened, ValueError otherwise.
[[noreturn]] void raise_error(const Error& error);

template <typename T>
T value_or_raise(Expected<T> result) {
  if (!result) raise_error(result.error());
  return std::move(*result);
}

}  // namespace staygo::python
