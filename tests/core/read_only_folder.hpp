#pragma once
// A folder nobody can create files in, root included (the tests run as root in CI, and root
// ignores permission bits): mode 0555 plus the immutable attribute (FS_IMMUTABLE_FL, as
// `chattr +i`). ok() says whether creating a file in it really fails; the attribute is removed
// again when the object goes, so the folder can be deleted.
#include <fcntl.h>
#include <linux/fs.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace staygo::testing {

class ReadOnlyFolder {
 public:
  // files: name -> content, created before the folder is made read-only.
  explicit ReadOnlyFolder(std::filesystem::path path,
                          const std::map<std::string, std::string>& files = {})
      : path_(std::move(path)) {
    std::filesystem::create_directories(path_);
    for (const auto& [name, content] : files) std::ofstream(path_ / name) << content;
    std::filesystem::permissions(
        path_, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec |
                   std::filesystem::perms::group_read | std::filesystem::perms::group_exec |
                   std::filesystem::perms::others_read | std::filesystem::perms::others_exec);
    set_immutable(true);
    const std::string probe = (path_ / "probe").string();
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    ok_ = fd < 0;
    if (fd >= 0) {
      ::close(fd);
      ::unlink(probe.c_str());
    }
  }
  ~ReadOnlyFolder() {
    set_immutable(false);
    std::error_code ignored;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all, ignored);
    std::filesystem::remove_all(path_, ignored);
  }
  ReadOnlyFolder(const ReadOnlyFolder&) = delete;
  ReadOnlyFolder& operator=(const ReadOnlyFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  bool ok() const { return ok_; }

 private:
  void set_immutable(bool on) {
    const int fd = ::open(path_.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd < 0) return;
    int flags = 0;
    if (::ioctl(fd, FS_IOC_GETFLAGS, &flags) == 0) {
      flags = on ? (flags | FS_IMMUTABLE_FL) : (flags & ~FS_IMMUTABLE_FL);
      ::ioctl(fd, FS_IOC_SETFLAGS, &flags);  // fails without the capability: ok() tells
    }
    ::close(fd);
  }

  std::filesystem::path path_;
  bool ok_ = false;
};

}  // namespace staygo::testing
