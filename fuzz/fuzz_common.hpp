#pragma once
// Shared by the file-reader fuzz targets: the input as a stream, and a check that stops the
// fuzzer (abort: libFuzzer reports it as a crash) when a reader broke its contract.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "core/expected.hpp"

namespace staygo::fuzz {

inline std::istringstream as_stream(const uint8_t* data, size_t size) {
  return std::istringstream(std::string(reinterpret_cast<const char*>(data), size));
}

inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "contract broken: %s\n", what);
    std::abort();
  }
}

// A refusal is one line that names the source (the fuzz inputs are all named "fuzz-input").
template <typename T>
void require_good_error(const Expected<T>& result) {
  if (result) return;
  const std::string& m = result.error().message;
  require(!m.empty(), "empty error message");
  require(m.find('\n') == std::string::npos, "error message spans lines");
  require(m.rfind("fuzz-input", 0) == 0, "error message does not start with the file name");
}

}  // namespace staygo::fuzz
