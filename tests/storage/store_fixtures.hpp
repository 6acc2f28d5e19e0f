#pragma once
// Test helpers: temporary directories and synthetic missions.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/splitmix64.hpp"
#include "core/text.hpp"
#include "storage/store.hpp"

namespace staygo::storage::testing::fixtures {

class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "staygo-store-XXXXXX").string();
    if (!mkdtemp(pattern.data())) std::abort();
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

#ifdef STAYGO_BINARY
// One run of the staygo command (args as the shell reads them) with its status and outputs.
struct Run {
  int status = -1;
  std::string out;
  std::string err;
};

inline Run staygo(const TempDir& dir, const std::string& args) {
  const auto out = dir.file("stdout.txt");
  const auto err = dir.file("stderr.txt");
  const std::string command = fmt::format("'{}' {} > '{}' 2> '{}'", STAYGO_BINARY, args, out, err);
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, file_bytes(out), file_bytes(err)};
}
#endif

// A mission of `pois` visits 70 s apart, decisions and events drawn from `seed`.
inline MissionRecord make_mission(int day, double start_clock_s, int pois, std::uint64_t seed,
                                  const std::string& fingerprint = "fp-test") {
  SplitMix64 rng(seed);
  MissionRecord m;
  m.plan_name = "test";
  m.fingerprint = fingerprint;
  m.day = day;
  m.start_clock_s = start_clock_s;
  double clock_s = start_clock_s + 30;
  for (int poi = 1; poi <= pois; ++poi) {
    policies::VisitOutcome v;
    v.poi = poi;
    v.clock_s = clock_s;
    v.hour = hour_of(clock_s);
    v.decision = rng.next_unit() < 0.5 ? policies::Decision::go : policies::Decision::wait;
    v.event = rng.next_unit() < 0.3;
    v.gain_s = 10;
    v.penalty_s = 20.25;
    m.visits.push_back(v);
    clock_s += 70;
  }
  m.end_clock_s = clock_s;
  m.daily_penalty_s = static_cast<double>(seed % 100);
  return m;
}

}  // namespace staygo::storage::testing::fixtures
