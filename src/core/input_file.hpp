#pragma once
// Reading a user's input file whole, for every reader: a missing file, a directory, an
// unreadable or oversized file is one error naming the file (never a C++ library's text), and
// a leading UTF-8 byte order mark is dropped.
#include <string>

#include "core/expected.hpp"

namespace staygo {

// `what` names the file's role in the message: "plan" -> "x.csv: cannot open the plan file".
Expected<std::string> read_input_file(const std::string& path, const std::string& what);

}  // namespace staygo
