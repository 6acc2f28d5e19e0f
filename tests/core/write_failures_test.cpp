// Every staygo command that writes, against a full disk (/dev/full, and a file-size limit that
// stops a regular file halfway) and a read-only folder: exit status 1, the file named on
// stderr, nothing half-written under the final name. Standard output likewise ("standard
// output"). fly and calibrate, which need a vehicle, are in tests/executor/cli_test.cpp.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "read_only_folder.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string err;
};

class WriteFailures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("staygo_write_failures_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A store and an experience file for export, history, advise and estimate.
    db_ = (dir_ / "exp.db").string();
    const std::string log = (dir_ / "m.csv").string();
    ASSERT_EQ(sh(bin() + " simulate --policy go --day 0 --log " + log + " >/dev/null").status, 0);
    ASSERT_EQ(sh(bin() + " record --db " + db_ + " --log " + log + " >/dev/null").status, 0);
    experience_ = (dir_ / "experience.csv").string();
    ASSERT_EQ(sh(bin() + " export --db " + db_ + " --out " + experience_).status, 0);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string bin() { return STAYGO_BINARY; }
  // Runs a shell command line; stderr is captured.
  static Result sh(const std::string& line) {
    const fs::path err = dir_ / "stderr.txt";
    const int rc = std::system(("(" + line + ") 2>" + err.string()).c_str());
    std::ifstream in(err);
    std::stringstream s;
    s << in.rdbuf();
    return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, s.str()};
  }
  // Substitutes the output name for every "{}" in a command's arguments.
  static std::string with(std::string args, const std::string& out) {
    for (auto at = args.find("{}"); at != std::string::npos; at = args.find("{}"))
      args.replace(at, 2, out);
    return args;
  }
  // Every command and option that writes a file: "{}" is the file.
  static std::vector<std::string> file_commands() {
    return {
        "traces --world stable --seed 0 --quiet --out {}",
        "simulate --policy oracle --scenario in-out --timeline {}",
        "simulate --policy go --day 3 --log {}",
        "run --policy go --world stable --scenario out --traces 0-0 --days 0-1 --csv {}",
        "validate v2 --timeline {}",
        "validate v1 --timeline {}",
        "export --db " + db_ + " --out {}",
    };
  }
  // Every command that prints its result on standard output.
  static std::vector<std::string> stdout_commands() {
    return {
        "--help",
        "timings",
        "timings --json",
        "simulate --policy go",
        "simulate --policy learned --day 2 --json",
        "validate v1",
        "traces --world stable --seed 0 --quiet --out -",
        "run --policy go --world stable --scenario out --traces 0-0 --days 0-1 --csv -",
        "export --db " + db_ + " --out -",
        "history --db " + db_,
        "estimate --experience " + experience_ + " --regressor tree",
        "advise --db " + db_ + " --plan paper --start 08:00",
        "reproduce --only V1 --no-figures --out " + (dir_ / "stdout_reproduce").string(),
    };
  }

  static fs::path dir_;
  static std::string db_;
  static std::string experience_;
};

fs::path WriteFailures::dir_;
std::string WriteFailures::db_;
std::string WriteFailures::experience_;

TEST_F(WriteFailures, EveryCommandWritesItsFileWhenItCan) {
  // The same commands succeed on a writable folder: the failures below are the disk's.
  for (const auto& args : file_commands()) {
    const fs::path out = dir_ / "ok.csv";
    fs::remove(out);
    const auto r = sh(bin() + " " + with(args, out.string()) + " >/dev/null");
    EXPECT_EQ(r.status, 0) << args << ": " << r.err;
    EXPECT_GT(fs::file_size(out), 0u) << args;
  }
}

TEST_F(WriteFailures, AFullDiskIsAnErrorNamingTheFile) {
  for (const auto& args : file_commands()) {
    const auto r = sh(bin() + " " + with(args, "/dev/full") + " >/dev/null");
    EXPECT_EQ(r.status, 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("/dev/full"), std::string::npos) << args << ": " << r.err;
    EXPECT_NE(r.err.find(std::strerror(ENOSPC)), std::string::npos) << args << ": " << r.err;
  }
}

TEST_F(WriteFailures, AReadOnlyFolderIsAnErrorNamingTheFile) {
  staygo::testing::ReadOnlyFolder folder(dir_ / "ro", {{"kept.csv", "old\n"}});
  ASSERT_TRUE(folder.ok()) << "cannot make a read-only folder on this machine";
  for (const auto& args : file_commands()) {
    for (const char* name : {"new.csv", "kept.csv"}) {
      const std::string out = (folder.path() / name).string();
      const auto r = sh(bin() + " " + with(args, out) + " >/dev/null");
      EXPECT_EQ(r.status, 1) << args << ": " << r.err;
      EXPECT_NE(r.err.find(out), std::string::npos) << args << ": " << r.err;
    }
  }
  std::ifstream kept(folder.path() / "kept.csv");
  std::string line;
  std::getline(kept, line);
  EXPECT_EQ(line, "old");
  EXPECT_FALSE(fs::exists(folder.path() / "new.csv"));
}

// The disk fills up in the middle of the file (a file-size limit of 4 KiB, writes past it fail
// with EFBIG): an error, and the old file is still there whole.
TEST_F(WriteFailures, AFileCutShortIsAnErrorAndTheOldFileStays) {
  for (const char* args : {"traces --world stable --seed 0 --quiet --out {}",
                           "simulate --policy oracle --scenario in-out --timeline {}"}) {
    const fs::path out = dir_ / "cut.csv";
    std::ofstream(out) << "old\n";
    const auto r =
        sh("trap '' XFSZ; ulimit -f 4; " + bin() + " " + with(args, out.string()) + " >/dev/null");
    EXPECT_EQ(r.status, 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(out.string()), std::string::npos) << args << ": " << r.err;
    std::ifstream in(out);
    std::stringstream s;
    s << in.rdbuf();
    EXPECT_EQ(s.str(), "old\n") << args;
    for (const auto& e : fs::directory_iterator(dir_)) {
      EXPECT_EQ(e.path().filename().string().find(".cut.csv"), std::string::npos)
          << "temporary file left: " << e.path();
    }
  }
}

TEST_F(WriteFailures, AFullStandardOutputIsAnError) {
  for (const auto& args : stdout_commands()) {
    const auto ok = sh(bin() + " " + args + " >/dev/null");
    EXPECT_EQ(ok.status, 0) << args << ": " << ok.err;
    const auto r = sh(bin() + " " + args + " >/dev/full");
    EXPECT_EQ(r.status, 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("standard output"), std::string::npos) << args << ": " << r.err;
  }
}

TEST_F(WriteFailures, AClosedStandardOutputIsAnError) {
  const auto r = sh(bin() + " timings >&-");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("standard output"), std::string::npos) << r.err;
}

TEST_F(WriteFailures, ReproduceIntoAFullDiskOrAReadOnlyFolderFails) {
  const std::string common = " --only V1,V2 --quiet --out ";
  auto r = sh(bin() + " reproduce" + common + "/dev/full");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("/dev/full"), std::string::npos) << r.err;
  staygo::testing::ReadOnlyFolder folder(dir_ / "ro_results");
  ASSERT_TRUE(folder.ok()) << "cannot make a read-only folder on this machine";
  for (const fs::path& out : {folder.path(), folder.path() / "sub"}) {
    r = sh(bin() + " reproduce" + common + out.string());
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  }
  // Cut short halfway through a file (E5.csv or a figure's, whichever is written first past
  // 4 KiB): an error naming that file, and the file is not there half-written.
  const fs::path cut = dir_ / "cut_results";
  r = sh("trap '' XFSZ; ulimit -f 4; " + bin() + " reproduce --only E5 --traces 2 --quiet --out " +
         cut.string());
  EXPECT_EQ(r.status, 1) << r.err;
  const std::string prefix = "staygo: " + cut.string() + "/";
  const auto end = r.err.find(": cannot write");
  ASSERT_TRUE(r.err.starts_with(prefix) && end != std::string::npos) << r.err;
  const fs::path named = r.err.substr(std::string("staygo: ").size(), end - 8);
  EXPECT_FALSE(fs::exists(named)) << named;
}

}  // namespace
