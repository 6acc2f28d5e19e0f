#pragma once
// CLI11 checks for options that bound a wait: a timeout of 0, a negative one, NaN or infinity
// would make the wait end at once or never, so each must be a finite time in (0, max].
#include <CLI/CLI.hpp>

#include <string>

namespace staygo::cli {

// "--link-timeout: 'nan' must be a finite number of seconds in (0, 86400]".
CLI::Validator finite_positive(double max = 86400.0, const std::string& unit = "seconds");

}  // namespace staygo::cli
