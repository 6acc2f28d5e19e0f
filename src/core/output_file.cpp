#include "core/output_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <signal.h>
#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <system_error>
#include <utility>

namespace staygo {

namespace {

namespace fs = std::filesystem;

Error failure(const fs::path& path, std::string_view what, int error_number) {
  return Error{ErrorCode::io_error,
               fmt::format("{}: {}: {}", path.string(), what, std::strerror(error_number))};
}

// This host's name as it goes into a temporary's name: anything but letters, digits, '-', '_'
// and '.' becomes '_' (a name never holds a '/').
const std::string& host_tag() {
  static const std::string tag = [] {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return std::string("host");
    std::string text(name);
    for (char& c : text)
      if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '-' && c != '_' && c != '.')
        c = '_';
    return text;
  }();
  return tag;
}

// ".NAME.HOST.": what every temporary of `target` written on this host starts with.
std::string temporary_prefix(const fs::path& target) {
  return fmt::format(".{}.{}.", target.filename().string(), host_tag());
}

// A new temporary's name beside `target`: ".NAME.HOST.PID-K.tmp". The host and the process
// say who may remove it when its writer died (remove_stale_temporaries); K tells apart the
// temporaries of one process.
fs::path temporary_for(const fs::path& folder, const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  return folder /
         fmt::format("{}{}-{}.tmp", temporary_prefix(target), ::getpid(), counter.fetch_add(1));
}

// The writing process of a temporary named `prefix` (temporary_prefix: its file, this host)
// then "PID-K.tmp"; 0 for any other name.
pid_t temporary_writer(const std::string& name, const std::string& prefix) {
  constexpr std::string_view suffix = ".tmp";
  if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return 0;
  const std::string_view middle(name.data() + prefix.size(),
                                name.size() - prefix.size() - suffix.size());
  const auto dash = middle.find('-');
  if (dash == std::string_view::npos || dash == 0 || dash + 1 == middle.size()) return 0;
  const auto digits = [](std::string_view t) {
    return std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (!digits(middle.substr(0, dash)) || !digits(middle.substr(dash + 1)) || dash > 9) return 0;
  return static_cast<pid_t>(std::stol(std::string(middle.substr(0, dash))));
}

// Writes all of `content`, resuming after short writes and signals. Returns 0 or errno.
int write_all(int fd, std::string_view content) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    content.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

// A device or a FIFO: written where it is, since renaming over it would replace it.
Status write_in_place(const fs::path& shown, const fs::path& target, std::string_view content) {
  const int fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return failure(shown, "cannot open for writing", errno);
  if (const int err = write_all(fd, content); err != 0) {
    ::close(fd);
    return failure(shown, "cannot write", err);
  }
  // A terminal, a pipe or /dev/null cannot be synced (EINVAL, EROFS); anything else is an error.
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS && errno != ENOTSUP) {
    const int err = errno;
    ::close(fd);
    return failure(shown, "cannot flush", err);
  }
  if (::close(fd) != 0) return failure(shown, "cannot close", errno);
  return Ok{};
}

// Syncs the folder so that the rename itself survives a power cut.
Status sync_folder(const fs::path& shown, const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return failure(shown, "cannot open its folder to sync it", errno);
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int err = errno;
    ::close(fd);
    return failure(shown, "cannot sync its folder", err);
  }
  ::close(fd);
  return Ok{};
}

Status write_replacing(const fs::path& shown, const fs::path& target, const struct stat* existing,
                       std::string_view content) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fs::path temporary;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    temporary = temporary_for(folder, target);
    // Mode 0666 less the umask, as for any new file; an existing file's mode is kept below.
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) return failure(shown, "cannot create", errno);
  }
  if (fd < 0) return failure(shown, "cannot create a temporary file beside it", EEXIST);
  auto abandon = [&](std::string_view what, int err) {
    ::close(fd);
    ::unlink(temporary.c_str());
    return failure(shown, what, err);
  };
  if (existing != nullptr && ::fchmod(fd, existing->st_mode & 07777) != 0) {
    return abandon("cannot keep its permissions", errno);
  }
  if (const int err = write_all(fd, content); err != 0) return abandon("cannot write", err);
  if (::fsync(fd) != 0) return abandon("cannot flush", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temporary.c_str());
    return failure(shown, "cannot close", err);
  }
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(temporary.c_str());
    return failure(shown, "cannot replace", err);
  }
  return sync_folder(shown, folder);
}

}  // namespace

Status write_output_file(const fs::path& path, std::string_view content) {
  if (path.empty()) return Error{ErrorCode::invalid_input, "an output file name is empty"};
  fs::path target = path;
  struct stat info {};
  if (::lstat(path.c_str(), &info) == 0 && S_ISLNK(info.st_mode)) {
    std::error_code ec;
    const fs::path resolved = fs::canonical(path, ec);
    // A dangling link is written through, which creates the file it names.
    if (ec) return write_in_place(path, path, content);
    target = resolved;
  }
  if (::stat(target.c_str(), &info) != 0) {
    if (errno != ENOENT) return failure(path, "cannot write", errno);
    return write_replacing(path, target, nullptr, content);
  }
  if (S_ISDIR(info.st_mode)) return failure(path, "cannot write", EISDIR);
  if (!S_ISREG(info.st_mode)) return write_in_place(path, target, content);
  return write_replacing(path, target, &info, content);
}

Status move_output_file(const fs::path& staged, const fs::path& path) {
  if (path.empty()) return Error{ErrorCode::invalid_input, "an output file name is empty"};
  // The bytes through write_output_file, for what a rename would not replace as it should.
  const auto copy = [&]() -> Status {
    const int in = ::open(staged.c_str(), O_RDONLY | O_CLOEXEC);
    if (in < 0) return failure(path, "cannot read the file to move", errno);
    std::string content;
    char buffer[1 << 16];
    for (;;) {
      const ssize_t n = ::read(in, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        const int err = errno;
        ::close(in);
        return failure(path, "cannot read the file to move", err);
      }
      if (n == 0) break;
      content.append(buffer, static_cast<std::size_t>(n));
    }
    ::close(in);
    auto written = write_output_file(path, content);
    ::unlink(staged.c_str());
    return written;
  };
  struct stat info {};
  bool existing = false;
  if (::lstat(path.c_str(), &info) == 0) {
    if (!S_ISREG(info.st_mode)) return copy();
    existing = true;
  } else if (errno != ENOENT) {
    return copy();  // write_output_file names what is wrong with the path
  }
  const int fd = ::open(staged.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return failure(path, "cannot open the file to move", errno);
  if (existing && ::fchmod(fd, info.st_mode & 07777) != 0) {
    const int err = errno;
    ::close(fd);
    return failure(path, "cannot keep its permissions", err);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    return failure(path, "cannot flush", err);
  }
  if (::close(fd) != 0) return failure(path, "cannot close", errno);
  if (::rename(staged.c_str(), path.c_str()) != 0) {
    if (errno == EXDEV) return copy();
    return failure(path, "cannot replace", errno);
  }
  return sync_folder(path, path.has_parent_path() ? path.parent_path() : fs::path("."));
}

Status probe_output_file(const fs::path& path) {
  if (path.empty()) return Error{ErrorCode::invalid_input, "an output file name is empty"};
  std::error_code ec;
  const fs::path target = fs::is_symlink(path, ec) ? fs::weakly_canonical(path, ec) : path;
  struct stat info {};
  if (::stat(target.c_str(), &info) == 0) {
    if (S_ISDIR(info.st_mode)) return failure(path, "cannot write", EISDIR);
    if (!S_ISREG(info.st_mode)) return Ok{};
  } else if (errno != ENOENT) {
    return failure(path, "cannot write", errno);
  }
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const fs::path probe =
      folder / fmt::format(".{}.{}.probe.tmp", target.filename().string(), ::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return failure(path, "cannot create", errno);
  ::close(fd);
  ::unlink(probe.c_str());
  return Ok{};
}

Expected<std::size_t> remove_stale_temporaries(const fs::path& path) {
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const std::string prefix = temporary_prefix(path);
  std::error_code ec;
  fs::directory_iterator entries(folder, ec);
  if (ec == std::errc::no_such_file_or_directory) return std::size_t{0};
  if (ec)
    return Error{ErrorCode::io_error,
                 fmt::format("{}: cannot list its folder: {}", path.string(), ec.message())};
  std::size_t removed = 0;
  for (const auto& entry : entries) {
    const fs::path& temporary = entry.path();
    const pid_t writer = temporary_writer(temporary.filename().string(), prefix);
    // Alive, or not ours to signal (EPERM): its file may be being written.
    if (writer <= 0 || writer == ::getpid() || ::kill(writer, 0) == 0 || errno != ESRCH) continue;
    if (::unlink(temporary.c_str()) != 0 && errno != ENOENT)
      return Error{
          ErrorCode::io_error,
          failure(temporary, "cannot remove this temporary of a dead process", errno).message};
    ++removed;
  }
  return removed;
}

Expected<StreamedOutputFile> StreamedOutputFile::create(const fs::path& path) {
  if (path.empty()) return Error{ErrorCode::invalid_input, "an output file name is empty"};
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path temporary = temporary_for(folder, path);
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return StreamedOutputFile(path, std::move(temporary), fd);
    if (errno != EEXIST)
      return Error{ErrorCode::io_error, failure(path, "cannot create", errno).message};
  }
  return Error{ErrorCode::io_error,
               failure(path, "cannot create a temporary file beside it", EEXIST).message};
}

StreamedOutputFile::StreamedOutputFile(StreamedOutputFile&& other) noexcept
    : path_(std::move(other.path_)),
      temporary_(std::move(other.temporary_)),
      fd_(std::exchange(other.fd_, -1)),
      buffer_(std::move(other.buffer_)) {}

StreamedOutputFile& StreamedOutputFile::operator=(StreamedOutputFile&& other) noexcept {
  if (this != &other) {
    abandon();
    path_ = std::move(other.path_);
    temporary_ = std::move(other.temporary_);
    fd_ = std::exchange(other.fd_, -1);
    buffer_ = std::move(other.buffer_);
  }
  return *this;
}

StreamedOutputFile::~StreamedOutputFile() { abandon(); }

void StreamedOutputFile::abandon() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(temporary_.c_str());
  fd_ = -1;
}

Status StreamedOutputFile::flush() {
  if (fd_ < 0) return Error{ErrorCode::io_error, path_.string() + ": already closed"};
  if (const int err = write_all(fd_, buffer_); err != 0) {
    abandon();
    return Error{ErrorCode::io_error, failure(path_, "cannot write", err).message};
  }
  buffer_.clear();
  return Ok{};
}

Status StreamedOutputFile::write(std::string_view content) {
  buffer_.append(content);
  if (buffer_.size() < (std::size_t{1} << 16)) return Ok{};
  return flush();
}

Status StreamedOutputFile::commit() {
  if (auto ok = flush(); !ok) return ok;
  const auto fail = [&](std::string_view what, int err) -> Status {
    abandon();
    return Error{ErrorCode::io_error, failure(path_, what, err).message};
  };
  if (::fsync(fd_) != 0) return fail("cannot flush", errno);
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temporary_.c_str());
    return Error{ErrorCode::io_error, failure(path_, "cannot close", err).message};
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(temporary_.c_str());
    return Error{ErrorCode::io_error, failure(path_, "cannot replace", err).message};
  }
  const fs::path folder = path_.has_parent_path() ? path_.parent_path() : fs::path(".");
  return sync_folder(path_, folder);
}

Status close_standard_output() {
  // std::cout shares stdout's buffer (sync_with_stdio): its flush may be the write that fails,
  // so errno is read after each step.
  errno = 0;
  std::cout.flush();
  int err = errno;
  const bool stream_failed = !std::cout;
  const bool flush_failed = std::fflush(stdout) != 0;
  if (err == 0) err = errno;
  const bool had_error = std::ferror(stdout) != 0;
  const bool close_failed = std::fclose(stdout) != 0;
  if (err == 0) err = errno;
  if (!stream_failed && !flush_failed && !had_error && !close_failed) return Ok{};
  if (err == 0) return Error{ErrorCode::io_error, "standard output: cannot write"};
  return Error{ErrorCode::io_error,
               fmt::format("standard output: cannot write: {}", std::strerror(err))};
}

}  // namespace staygo
