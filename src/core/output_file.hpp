#pragma once
// The one way staygo writes an output file, so that a full disk or a read-only folder is an
// error naming the file, never a silent success, and a failed write never leaves a
// half-written file under the final name.
//
// A regular file (or a name that does not exist yet) is written to a temporary name in the same
// folder, flushed, fsynced and renamed over the final name: readers see the old file or the
// whole new one. Anything else (a device such as /dev/full or /dev/stdout, a FIFO) cannot be
// replaced by a rename and is written in place, every write and the close checked.
// A symbolic link is followed: the file it points to is replaced, the link is kept.
#include <filesystem>
#include <string>
#include <string_view>

#include "core/expected.hpp"

namespace staygo {

// Writes `content` to `path` as above. The error reads "<path>: <what failed>: <reason>".
Status write_output_file(const std::filesystem::path& path, std::string_view content);

// Puts the complete file `staged` (written by another program, e.g. gnuplot, in a folder on
// path's file system) under `path` with write_output_file's guarantee, without copying it:
// fsynced, renamed over `path` (an existing file keeps its permissions), the folder synced.
// Where write_output_file would not rename (a link, a device, a FIFO) or the rename crosses file
// systems, its bytes are written by write_output_file and `staged` is removed. Errors name `path`.
Status move_output_file(const std::filesystem::path& staged, const std::filesystem::path& path);

// Checks, before a long computation, that `path` can be written: its folder exists and takes a
// new file (one is created and removed). A device or FIFO is only checked to exist. The
// error reads as write_output_file's would.
Status probe_output_file(const std::filesystem::path& path);

// Temporaries are named ".NAME.HOST.PID-K.tmp" beside the file NAME: HOST this host's name,
// PID the writing process. Removes the temporaries of `path` that a process of this host left
// when it died (killed before its rename: no live process has that PID) and returns how many.
// A temporary of another host, of a live process or of another file is never touched: on a
// folder shared by a cluster's nodes, another node's writer cannot be seen from here. (Two
// containers given the same host name but separate process ids would defeat this.)
Expected<std::size_t> remove_stale_temporaries(const std::filesystem::path& path);

// A regular file written in pieces (a sweep shard's results, cell by cell) with the same
// guarantee, without holding the whole content in memory: the pieces go to a temporary file
// beside `path` (named as above), commit() fsyncs it and renames it over `path`.
// Before commit(), or when the process dies, `path` is untouched; the destructor of an
// uncommitted file removes its temporary (a killed process leaves it behind, never the name).
class StreamedOutputFile {
 public:
  static Expected<StreamedOutputFile> create(const std::filesystem::path& path);
  StreamedOutputFile(StreamedOutputFile&& other) noexcept;
  StreamedOutputFile& operator=(StreamedOutputFile&& other) noexcept;
  StreamedOutputFile(const StreamedOutputFile&) = delete;
  StreamedOutputFile& operator=(const StreamedOutputFile&) = delete;
  ~StreamedOutputFile();

  // Buffered; a failed write is reported here or by commit(), naming `path`.
  Status write(std::string_view content);
  Status commit();

 private:
  StreamedOutputFile(std::filesystem::path path, std::filesystem::path temporary, int fd)
      : path_(std::move(path)), temporary_(std::move(temporary)), fd_(fd) {}
  Status flush();
  void abandon();

  std::filesystem::path path_;
  std::filesystem::path temporary_;
  int fd_ = -1;
  std::string buffer_;
};

// Flushes and closes standard output (C stdio and std::cout), for the end of a command: a
// failed write, flush or close anywhere since the start is an error naming "standard output".
// Nothing may be written to standard output afterwards.
Status close_standard_output();

}  // namespace staygo
