// write_output_file: the whole content or nothing under the final name, every failure an error
// naming the file; devices and FIFOs written in place, never replaced.
#include "core/output_file.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "read_only_folder.hpp"

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class OutputFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("staygo_output_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Every name in the folder: no temporary file may be left behind.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename());
    std::sort(out.begin(), out.end());
    return out;
  }
  fs::path dir_;
};

TEST_F(OutputFile, WritesANewFileWithTheUsualModeAndLeavesNothingElse) {
  const std::string text(100000, 'x');
  ASSERT_TRUE(staygo::write_output_file(dir_ / "a.csv", text));
  EXPECT_EQ(slurp(dir_ / "a.csv"), text);
  EXPECT_EQ(names(), std::vector<std::string>{"a.csv"});
  const mode_t mask = ::umask(0);
  ::umask(mask);
  struct stat info {};
  ASSERT_EQ(::stat((dir_ / "a.csv").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0666 & ~mask);
}

TEST_F(OutputFile, ReplacesAnExistingFileKeepingItsPermissions) {
  std::ofstream(dir_ / "a.csv") << "old content that is longer than the new one\n";
  fs::permissions(dir_ / "a.csv", fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_TRUE(staygo::write_output_file(dir_ / "a.csv", "new\n"));
  EXPECT_EQ(slurp(dir_ / "a.csv"), "new\n");
  EXPECT_EQ(fs::status(dir_ / "a.csv").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(names(), std::vector<std::string>{"a.csv"});
}

TEST_F(OutputFile, AFullDeviceIsAnErrorNamingIt) {
  const auto status = staygo::write_output_file("/dev/full", "some text\n");
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find("/dev/full"), std::string::npos);
  EXPECT_NE(status.error().message.find(std::strerror(ENOSPC)), std::string::npos)
      << status.error().message;
  // Still the device: never renamed over.
  struct stat info {};
  ASSERT_EQ(::stat("/dev/full", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
}

TEST_F(OutputFile, DevNullIsWrittenInPlace) {
  EXPECT_TRUE(staygo::write_output_file("/dev/null", "discarded\n"));
  struct stat info {};
  ASSERT_EQ(::stat("/dev/null", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
}

TEST_F(OutputFile, AFifoIsWrittenInPlaceAndStaysAFifo) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  const std::string text(200000, 'y');  // more than a pipe holds: the reader must drain it
  const auto status = staygo::write_output_file(fifo, text);
  reader.join();
  ASSERT_TRUE(status) << status.error().message;
  EXPECT_EQ(received, text);
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(names(), std::vector<std::string>{"pipe"});
}

TEST_F(OutputFile, ASymbolicLinkIsKeptAndItsTargetReplaced) {
  std::ofstream(dir_ / "target.csv") << "old\n";
  fs::create_symlink("target.csv", dir_ / "link.csv");
  ASSERT_TRUE(staygo::write_output_file(dir_ / "link.csv", "new\n"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(slurp(dir_ / "target.csv"), "new\n");
  EXPECT_EQ(names(), (std::vector<std::string>{"link.csv", "target.csv"}));
}

TEST_F(OutputFile, AFolderIsNotAFile) {
  const auto status = staygo::write_output_file(dir_, "x");
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find(dir_.string()), std::string::npos);
  EXPECT_TRUE(fs::is_directory(dir_));
}

TEST_F(OutputFile, AMissingFolderIsAnErrorNamingTheFile) {
  const auto status = staygo::write_output_file(dir_ / "no" / "such.csv", "x");
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find((dir_ / "no" / "such.csv").string()), std::string::npos);
}

TEST_F(OutputFile, AReadOnlyFolderIsAnErrorAndItsFileStaysAsItWas) {
  staygo::testing::ReadOnlyFolder folder(dir_ / "ro", {{"kept.csv", "old\n"}});
  ASSERT_TRUE(folder.ok()) << "cannot make a read-only folder on this machine";
  for (const char* name : {"new.csv", "kept.csv"}) {
    const auto status = staygo::write_output_file(folder.path() / name, "new\n");
    ASSERT_FALSE(status) << name;
    EXPECT_NE(status.error().message.find((folder.path() / name).string()), std::string::npos)
        << status.error().message;
  }
  EXPECT_FALSE(fs::exists(folder.path() / "new.csv"));
  EXPECT_EQ(slurp(folder.path() / "kept.csv"), "old\n");
}

// A disk that fills up in the middle of the file (here a file-size limit: writes past it fail
// with EFBIG): the error names the file, the old content is still there whole, and no
// temporary file is left.
TEST_F(OutputFile, AWriteThatFailsHalfwayLeavesTheOldFileWhole) {
  std::ofstream(dir_ / "a.csv") << "old\n";
  struct rlimit saved {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  auto* previous = ::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const auto status = staygo::write_output_file(dir_ / "a.csv", std::string(100000, 'z'));
  ::setrlimit(RLIMIT_FSIZE, &saved);
  ::signal(SIGXFSZ, previous);
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find((dir_ / "a.csv").string()), std::string::npos);
  EXPECT_NE(status.error().message.find(std::strerror(EFBIG)), std::string::npos)
      << status.error().message;
  EXPECT_EQ(slurp(dir_ / "a.csv"), "old\n");
  EXPECT_EQ(names(), std::vector<std::string>{"a.csv"});
}

TEST_F(OutputFile, TheProbeSeesAReadOnlyFolderAndLeavesNothing) {
  EXPECT_TRUE(staygo::probe_output_file(dir_ / "a.csv"));
  EXPECT_TRUE(staygo::probe_output_file("/dev/full"));  // a device: only its existence
  EXPECT_TRUE(names().empty());
  staygo::testing::ReadOnlyFolder folder(dir_ / "ro");
  ASSERT_TRUE(folder.ok()) << "cannot make a read-only folder on this machine";
  const auto status = staygo::probe_output_file(folder.path() / "a.csv");
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find((folder.path() / "a.csv").string()), std::string::npos);
}

// A process that dies before its commit (killed, or _exit: no destructor runs) leaves its
// temporary. remove_stale_temporaries removes those of dead processes of this host, and keeps
// a live process's (this one's, a child still writing), another host's, another file's and any
// name it does not make.
TEST_F(OutputFile, StaleTemporariesOfDeadWritersOnThisHostAreRemovedAndNothingElse) {
  const fs::path target = dir_ / "results.tsv";
  // A child that opens a temporary of `file`, then dies at once or waits to be killed.
  const auto child_writing = [](const fs::path& file, bool wait) {
    int ready[2];
    EXPECT_EQ(::pipe(ready), 0);
    const pid_t pid = ::fork();
    if (pid == 0) {
      auto out = staygo::StreamedOutputFile::create(file);
      if (!out || !out->write("cells\n")) ::_exit(1);
      (void)!::write(ready[1], "r", 1);
      if (wait) ::pause();
      ::_exit(0);
    }
    char c = 0;
    EXPECT_EQ(::read(ready[0], &c, 1), 1);
    ::close(ready[0]);
    ::close(ready[1]);
    return pid;
  };
  const auto reap = [](pid_t pid) {
    int status = 0;
    return ::waitpid(pid, &status, 0) == pid;
  };
  const pid_t dead = child_writing(target, false);
  ASSERT_TRUE(reap(dead));
  const pid_t other_file = child_writing(dir_ / "other.tsv", false);
  ASSERT_TRUE(reap(other_file));
  ASSERT_EQ(names().size(), 2U);
  // The dead writer's name: ".results.tsv.HOST.PID-K.tmp".
  std::string left;
  for (const auto& name : names())
    if (name.rfind(".results.tsv.", 0) == 0) left = name;
  const std::string pid_part = fmt::format(".{}-", dead);
  const auto at = left.rfind(pid_part);
  ASSERT_NE(at, std::string::npos) << left;
  ASSERT_GT(at, std::string(".results.tsv").size()) << left;
  const std::string host = left.substr(13, at - 13);
  ASSERT_FALSE(host.empty());
  EXPECT_EQ(left.substr(left.size() - 4), ".tmp");
  // Names it must keep: another host's, malformed ones, pid 0 (kill(0) would be the group).
  const std::vector<std::string> foreign = {
      ".results.tsv.other-node" + pid_part + "0.tmp",
      ".results.tsv." + host + ".abc-0.tmp",
      ".results.tsv." + host + ".-0.tmp",
      ".results.tsv." + host + ".0-0.tmp",
      ".results.tsv." + host + pid_part + "0.tmp.bak",
      "results.tsv." + host + pid_part + "0.tmp",
  };
  for (const auto& name : foreign) std::ofstream(dir_ / name) << "x";
  // Live writers: this process, and a child still writing.
  auto mine = staygo::StreamedOutputFile::create(target);
  ASSERT_TRUE(mine);
  const pid_t writing = child_writing(target, true);
  const auto before = names();
  ASSERT_EQ(before.size(), 2 + foreign.size() + 2);

  auto removed = staygo::remove_stale_temporaries(target);
  ASSERT_TRUE(removed) << removed.error().message;
  EXPECT_EQ(*removed, 1U);
  auto want = before;
  want.erase(std::find(want.begin(), want.end(), left));
  EXPECT_EQ(names(), want);

  // Killed, the child's temporary is stale too; then nothing is left to remove.
  ASSERT_EQ(::kill(writing, SIGKILL), 0);
  ASSERT_TRUE(reap(writing));
  removed = staygo::remove_stale_temporaries(target);
  ASSERT_TRUE(removed) << removed.error().message;
  EXPECT_EQ(*removed, 1U);
  EXPECT_EQ(names().size(), want.size() - 1);
  removed = staygo::remove_stale_temporaries(target);
  ASSERT_TRUE(removed);
  EXPECT_EQ(*removed, 0U);
  // This process's own file commits as usual.
  ASSERT_TRUE(mine->write("done\n"));
  ASSERT_TRUE(mine->commit());
  EXPECT_EQ(slurp(target), "done\n");
  // A folder that does not exist holds nothing to remove.
  removed = staygo::remove_stale_temporaries(dir_ / "none" / "results.tsv");
  ASSERT_TRUE(removed);
  EXPECT_EQ(*removed, 0U);
}

// move_output_file: a file another program wrote (gnuplot's images, in a private folder) is
// put under its name by a rename, with write_output_file's rules for what is already there.
TEST_F(OutputFile, AMovedFileReplacesTheOldOneKeepingItsPermissions) {
  fs::create_directories(dir_ / "staging");
  std::ofstream(dir_ / "staging" / "a.png") << "new image\n";
  ASSERT_TRUE(staygo::move_output_file(dir_ / "staging" / "a.png", dir_ / "a.png"));
  EXPECT_EQ(slurp(dir_ / "a.png"), "new image\n");
  EXPECT_FALSE(fs::exists(dir_ / "staging" / "a.png"));
  std::ofstream(dir_ / "staging" / "a.png") << "newer\n";
  fs::permissions(dir_ / "a.png", fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_TRUE(staygo::move_output_file(dir_ / "staging" / "a.png", dir_ / "a.png"));
  EXPECT_EQ(slurp(dir_ / "a.png"), "newer\n");
  EXPECT_EQ(fs::status(dir_ / "a.png").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(names(), (std::vector<std::string>{"a.png", "staging"}));
  EXPECT_TRUE(fs::is_empty(dir_ / "staging"));
}

TEST_F(OutputFile, AMovedFileGoesThroughALinkAndIntoADevice) {
  std::ofstream(dir_ / "target.png") << "old\n";
  fs::create_symlink("target.png", dir_ / "link.png");
  std::ofstream(dir_ / "staged.png") << "new\n";
  ASSERT_TRUE(staygo::move_output_file(dir_ / "staged.png", dir_ / "link.png"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.png"));
  EXPECT_EQ(slurp(dir_ / "target.png"), "new\n");
  EXPECT_EQ(names(), (std::vector<std::string>{"link.png", "target.png"}));
  std::ofstream(dir_ / "staged.png") << "bytes\n";
  const auto full = staygo::move_output_file(dir_ / "staged.png", "/dev/full");
  ASSERT_FALSE(full);
  EXPECT_NE(full.error().message.find("/dev/full"), std::string::npos) << full.error().message;
  struct stat info {};
  ASSERT_EQ(::stat("/dev/full", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
}

TEST_F(OutputFile, AMoveIntoAReadOnlyFolderIsAnErrorNamingTheFile) {
  staygo::testing::ReadOnlyFolder folder(dir_ / "ro", {{"kept.png", "old\n"}});
  ASSERT_TRUE(folder.ok()) << "cannot make a read-only folder on this machine";
  for (const char* name : {"new.png", "kept.png"}) {
    std::ofstream(dir_ / "staged.png") << "new\n";
    const auto status = staygo::move_output_file(dir_ / "staged.png", folder.path() / name);
    ASSERT_FALSE(status) << name;
    EXPECT_NE(status.error().message.find((folder.path() / name).string()), std::string::npos)
        << status.error().message;
  }
  EXPECT_FALSE(fs::exists(folder.path() / "new.png"));
  EXPECT_EQ(slurp(folder.path() / "kept.png"), "old\n");
}

}  // namespace
