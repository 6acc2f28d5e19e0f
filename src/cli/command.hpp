#pragma once
// The command table: every cmd_*.cpp defines one subcommand and registers it at static
// initialisation (the files are compiled into the executable, so none is dropped by the linker).
//
//   static const staygo::cli::Registration reg{"timings", "Print flight timings", setup_fn};
//
// setup_fn adds the options to its CLI::App and returns the function that runs the command.
// A command returns its exit status: 0 success, 2 bad input (after printing one line to stderr
// that names the file and line or the option), 1 for other failures.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "core/expected.hpp"

namespace staygo::cli {

using Runner = std::function<int()>;
using Setup = std::function<Runner(CLI::App&)>;

struct CommandInfo {
  std::string name;
  std::string description;
  Setup setup;
  int order;  // position in --help
};

std::vector<CommandInfo>& command_table();

struct Registration {
  Registration(std::string name, std::string description, Setup setup, int order = 100) {
    command_table().push_back({std::move(name), std::move(description), std::move(setup), order});
  }
};

// Prints "staygo: <message>" to stderr and returns 2: the one exit path for bad input.
int input_error(const std::string& message);

// A store's failure (locked, corrupt, not a store, refused): printed as input_error does,
// exit status 2. The one place where a locked store will get its own status once Error
// carries an error code.
int store_error(const staygo::Error& error);

}  // namespace staygo::cli
