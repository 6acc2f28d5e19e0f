#include "core/input_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

#include "core/limits.hpp"
#include "core/text.hpp"

namespace staygo {

Expected<std::string> read_input_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    return Error{ErrorCode::not_found,
                 fmt::format("{}: cannot open the {} file (no such file)", path, what)};
  if (std::filesystem::is_directory(status))
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: is a directory, not a {} file", path, what)};
  if (std::filesystem::is_regular_file(status)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > static_cast<std::uintmax_t>(limits::kMaxTextFileBytes))
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}: {} bytes is larger than a {} file may be ({} MiB)", path, size,
                               what, limits::kMaxTextFileBytes >> 20)};
  }
  std::ifstream file(path, std::ios::binary);
  if (!file)
    return Error{ErrorCode::io_error, fmt::format("{}: cannot open the {} file", path, what)};
  std::string text;
  // Read in chunks, so a pipe or device is bounded too.
  char buffer[65536];
  while (file) {
    file.read(buffer, sizeof buffer);
    text.append(buffer, static_cast<std::size_t>(file.gcount()));
    if (static_cast<std::int64_t>(text.size()) > limits::kMaxTextFileBytes)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}: larger than a {} file may be ({} MiB)", path, what,
                               limits::kMaxTextFileBytes >> 20)};
  }
  if (file.bad())
    return Error{ErrorCode::io_error, fmt::format("{}: cannot read the {} file", path, what)};
  if (text.size() >= 3 && skip_bom(text).size() == text.size() - 3) text.erase(0, 3);
  return text;
}

}  // namespace staygo
