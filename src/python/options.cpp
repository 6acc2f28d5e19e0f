#include "python/options.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "core/text.hpp"

namespace py = pybind11;

namespace staygo::python {

namespace {

// The option's text for a Python value: ranges as the CLI spells them ("0-19"), numbers so
// they read back to the same double (Python's repr is the shortest text that round-trips).
std::string option_text(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::tuple>(value) || py::isinstance<py::list>(value)) {
    const auto items = value.cast<py::sequence>();
    if (items.size() == 2) {  // a range (first, last), inclusive as the CLI's A-B
      return fmt::format("{}-{}", option_text(items[0]), option_text(items[1]));
    }
  }
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value))
    return py::repr(value).cast<std::string>();
  return py::str(value).cast<std::string>();
}

}  // namespace

std::vector<std::string> keyword_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const auto* o : app.get_options()) {
    auto n = o->get_name();
    if (n == "--help" || n.size() < 3) continue;
    std::replace(n.begin(), n.end(), '-', '_');
    names.push_back(n.substr(2));
  }
  return names;
}

void apply_options(CLI::App& app, const py::dict& options, const std::string& what) {
  std::vector<std::string> args;
  for (const auto& [key, value] : options) {
    if (value.is_none()) continue;
    const auto name = key.cast<std::string>();
    std::string option = "--" + name;
    std::replace(option.begin(), option.end(), '_', '-');
    if (app.get_option_no_throw(option) == nullptr || option == "--help") {
      const auto known = keyword_names(app);
      throw py::value_error(
          fmt::format("{}: unknown option '{}' (options: {})", what, name, fmt::join(known, ", ")));
    }
    // A dict is a repeatable NAME=VALUE option: world_param={"high": 0.7} is
    // --world-param high=0.7 (once per item).
    if (py::isinstance<py::dict>(value)) {
      for (const auto& [k, v] : value.cast<py::dict>()) {
        args.push_back(option);
        args.push_back(fmt::format("{}={}", py::str(k).cast<std::string>(), option_text(v)));
      }
      continue;
    }
    auto text = option_text(value);
    // As the staygo command refuses "--plan ''" (cli/main.cpp): an empty value is never meant.
    if (trim(text).empty()) throw py::value_error(fmt::format("{}: an empty value", option));
    args.push_back(option);
    args.push_back(std::move(text));
  }
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector in reverse order
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    throw py::value_error(e.what());
  }
}

void raise_error(const Error& error) {
  const auto& m = error.message;
  // A missing file by its code; loaders that do not set one yet by their one wording:
  // "<file>: cannot open the <what> file|table".
  if (error.code == ErrorCode::not_found || m.find(": cannot open the ") != std::string::npos) {
    PyErr_SetString(PyExc_FileNotFoundError, m.c_str());
    throw py::error_already_set();
  }
  throw py::value_error(m);
}

}  // namespace staygo::python
