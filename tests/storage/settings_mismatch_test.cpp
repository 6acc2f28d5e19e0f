// A store keeps the settings it was made with. `run --db`, `fly --db` and `advise` refuse
// learned-policy options that disagree with them (one line naming both, exit 2, store
// unchanged); without those options they use, and label rows with, the store's settings.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "storage/store.hpp"
#include "store_fixtures.hpp"

namespace staygo::storage {
namespace {

using testing::fixtures::TempDir;

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Run {
  int status = -1;
  std::string out;
  std::string err;
};

Run staygo(const TempDir& dir, const std::string& args) {
  const auto out = dir.file("stdout.txt");
  const auto err = dir.file("stderr.txt");
  const std::string command = fmt::format("'{}' {} > '{}' 2> '{}'", STAYGO_BINARY, args, out, err);
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, file_bytes(out), file_bytes(err)};
}

// The policy column of each CSV row.
std::vector<std::string> policies_of(const std::string& csv) {
  std::vector<std::string> out;
  std::size_t at = csv.find('\n');
  while (at != std::string::npos && at + 1 < csv.size()) {
    const auto comma = csv.find(',', at + 1);
    out.push_back(csv.substr(at + 1, comma - at - 1));
    at = csv.find('\n', at + 1);
  }
  return out;
}

TEST(StoreSettings, TheCommandLineMustAgreeWithTheStore) {
  TempDir dir;
  const auto db = dir.file("linear8.db");
  const auto run = [&](const std::string& extra, const std::string& days) {
    return staygo(dir, fmt::format("run --policy learned --db '{}' --traces 0-0 --days {} {} "
                                   "--csv '{}'",
                                   db, days, extra, dir.file("rows.csv")));
  };
  auto r = run("--regressor linear --memory 8", "0-2");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const auto& p : policies_of(file_bytes(dir.file("rows.csv"))))
    EXPECT_EQ(p, "learned-linear-H8-reset1");
  const auto before = file_bytes(db);

  // The default tree H = 12 asked for explicitly: refused, naming both.
  for (const std::string asked : {"--regressor tree", "--memory 12", "--regressor tree --memory 12",
                                  "--reset reset2", "--op-time 900"}) {
    r = run(asked, "3-4");
    EXPECT_EQ(r.status, 2) << asked << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("the command line asks for " + asked), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(db + " was made with linear, H = 8, reset1"), std::string::npos) << r.err;
    EXPECT_EQ(file_bytes(db), before) << asked;
  }
  r = staygo(dir, fmt::format("advise --db '{}' --start 08:00 --memory 12", db));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("asks for --memory 12"), std::string::npos) << r.err;
  // fly checks before it opens the link (nothing listens on port 9).
  r = staygo(dir, fmt::format("fly --connect udp:127.0.0.1:9 --db '{}' --events trace:0:3 "
                              "--regressor bayes --connect-timeout 1",
                              db));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("asks for --regressor bayes"), std::string::npos) << r.err;
  EXPECT_EQ(file_bytes(db), before);

  // Options that agree, or none: the store's settings, and rows labelled with them.
  r = run("--regressor linear", "3-3");
  ASSERT_EQ(r.status, 0) << r.err;
  r = run("", "4-4");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = policies_of(file_bytes(dir.file("rows.csv")));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0], "learned-linear-H8-reset1");
  r = staygo(dir, fmt::format("advise --db '{}' --start 08:00 --json", db));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["settings"]["regressor"], "linear");
  EXPECT_EQ(j["settings"]["memory"], 8);
  EXPECT_EQ(j["missions"], 5);
}

}  // namespace
}  // namespace staygo::storage
