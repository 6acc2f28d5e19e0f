// Links never hang: every timeout option is a finite positive time; `fly` against a peer that
// never sends an autopilot HEARTBEAT (silent, or flooding other frames) gives up within its
// --connect-timeout; a --process command that outlives --process-timeout is killed with its
// whole process group. Bounds are generous (the machine is loaded): `timeout 120` around every
// command, so a hang shows as status 124, not as a stuck test.
#include <arpa/inet.h>
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "executor/mission_executor.hpp"
#include "executor/vehicle_link.hpp"
#include "fake_vehicle.hpp"
#include "mavlink/codec.hpp"
#include "mavlink/messages.hpp"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status = -1;
  std::string err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class LinkLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("staygo_links_{}_{}", getpid(),
                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    plan_ = (dir_ / "plan.csv").string();
    std::ofstream(plan_) << "x_m,y_m\n0,0\n50,0\n100,0\n";
    const auto world = (dir_ / "world.toml").string();
    std::ofstream(world) << "name = \"small\"\ndays = 10\ndefault_probability = 0.5\n"
                            "[regions]\nall = { pois = \"1-2\" }\n";
    plan_ += " --world " + world;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // staygo ARGS under `timeout 120`; stdout discarded, stderr kept.
  Outcome staygo(const std::string& args) const {
    const auto err = dir_ / "stderr.txt";
    const std::string cmd =
        fmt::format("timeout 120 '{}' {} > /dev/null 2> '{}'", STAYGO_BINARY, args, err.string());
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(err)};
  }

  fs::path dir_;
  std::string plan_;
};

// A UDP socket on 127.0.0.1 with an ephemeral port.
struct UdpPeer {
  UdpPeer() {
    fd = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) std::abort();
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ~UdpPeer() { close(fd); }
  std::string url() const { return fmt::format("udp:127.0.0.1:{}", port); }
  int fd = -1;
  uint16_t port = 0;
};

TEST_F(LinkLimits, EveryTimeoutOptionMustBeFiniteAndPositive) {
  const std::string fly = "fly --connect udp:127.0.0.1:9 --plan " + plan_ + " --events trace:0:0";
  for (const std::string option :
       {"--link-timeout", "--connect-timeout", "--process-timeout", "--telemetry-rate"}) {
    for (const std::string value : {"0", "-1", "nan", "inf", "-inf", "1e400", "x"}) {
      const auto r = staygo(fmt::format("{} {} {}", fly, option, value));
      EXPECT_EQ(r.status, 2) << option << " " << value << ": " << r.err;
      EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
  }
  for (const std::string value : {"0", "-1", "nan", "inf"}) {
    auto r = staygo("calibrate --connect udp:127.0.0.1:9 --link-timeout " + value);
    EXPECT_EQ(r.status, 2) << value << ": " << r.err;
    r = staygo("calibrate --connect udp:127.0.0.1:9 --connect-timeout " + value);
    EXPECT_EQ(r.status, 2) << value << ": " << r.err;
    r = staygo("vehicle --listen tcp:127.0.0.1:0 --duration " + value);
    EXPECT_EQ(r.status, 2) << value << ": " << r.err;
    EXPECT_NE(r.err.find("--duration"), std::string::npos) << r.err;
    r = staygo("vehicle --listen tcp:127.0.0.1:0 --speedup " + value);
    EXPECT_EQ(r.status, 2) << value << ": " << r.err;
  }
}

TEST_F(LinkLimits, TheLibraryRefusesEndlessTimeoutsToo) {
  staygo::executor::LinkOptions link;
  EXPECT_TRUE(staygo::executor::validate(link));
  for (const double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    link.connect_timeout_s = bad;
    EXPECT_FALSE(staygo::executor::validate(link)) << bad;
    staygo::executor::ExecutorOptions options;
    EXPECT_TRUE(staygo::executor::validate(options));
    options.process_timeout_s = bad;
    EXPECT_FALSE(staygo::executor::validate(options)) << bad;
  }
}

TEST_F(LinkLimits, ASilentUdpPeerIsGivenUpOnWithinTheConnectTimeout) {
  UdpPeer peer;  // bound, never answers
  const auto r = staygo("fly --connect " + peer.url() + " --plan " + plan_ +
                        " --events trace:0:0 --connect-timeout 2");
  ASSERT_NE(r.status, 124) << "fly did not give up: " << r.err;
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("no HEARTBEAT from an autopilot within 2 s on " + peer.url()),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--connect-timeout"), std::string::npos) << r.err;
}

TEST_F(LinkLimits, APeerFloodingFramesButNoAutopilotHeartbeatIsGivenUpOnToo) {
  UdpPeer peer;
  std::atomic<bool> stop{false};
  // Answers the first datagram with an endless stream of GCS heartbeats and garbage bytes.
  std::thread flood([&] {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    uint8_t buf[512];
    timeval tv{0, 200'000};
    setsockopt(peer.fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    while (!stop &&
           recvfrom(peer.fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len) < 0) {
    }
    staygo::mavlink::Heartbeat gcs;
    gcs.type = static_cast<uint8_t>(staygo::mavlink::MavType::gcs);
    gcs.autopilot = static_cast<uint8_t>(staygo::mavlink::MavAutopilot::invalid);
    const auto frame = staygo::mavlink::encode(gcs, 7, 1, 0);
    const uint8_t garbage[64] = {0x11, 0x22, 0x33};
    while (!stop) {
      sendto(peer.fd, frame.data(), frame.size(), 0, reinterpret_cast<sockaddr*>(&from), len);
      sendto(peer.fd, garbage, sizeof garbage, 0, reinterpret_cast<sockaddr*>(&from), len);
    }
  });
  const auto r = staygo("fly --connect " + peer.url() + " --plan " + plan_ +
                        " --events trace:0:0 --connect-timeout 2");
  stop = true;
  flood.join();
  ASSERT_NE(r.status, 124) << "fly did not give up: " << r.err;
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("no HEARTBEAT from an autopilot within 2 s"), std::string::npos) << r.err;
}

// "S", "R", "Z"... of /proc/PID/stat, or "" when the process is gone.
std::string process_state(const std::string& pid) {
  std::ifstream in("/proc/" + pid + "/stat");
  std::string line;
  if (!std::getline(in, line)) return "";
  const auto close_paren = line.rfind(')');
  return close_paren == std::string::npos ? "" : line.substr(close_paren + 2, 1);
}

TEST_F(LinkLimits, AProcessThatOutlivesItsTimeoutIsKilledWithItsGroup) {
  staygo::testing::FakeVehicle vehicle(20);
  const auto pids = dir_ / "pids.txt";
  // The shell starts a grandchild that would sleep for 1000 s, notes both pids, and waits.
  const std::string process =
      fmt::format("sleep 1000 & echo $$ $! > {}; wait; exit 0", pids.string());
  const auto fly =
      staygo("fly --connect " + vehicle.url() + " --plan " + plan_ +
             " --policy wait --proc-time 2 --process-timeout 20 --process '" + process + "'");
  ASSERT_NE(fly.status, 124) << "staygo waited for the child: " << fly.err;
  EXPECT_EQ(fly.status, 1) << fly.err;
  EXPECT_NE(fly.err.find("no processing result in time"), std::string::npos) << fly.err;
  EXPECT_NE(fly.err.find("mission aborted"), std::string::npos) << fly.err;
  std::istringstream in(slurp(pids));
  std::string shell, grandchild;
  ASSERT_TRUE(in >> shell >> grandchild) << slurp(pids);
  // Gone, or a zombie waiting for its (re)parent: either way not sleeping any more.
  for (const auto& pid : {shell, grandchild}) {
    const auto state = process_state(pid);
    EXPECT_TRUE(state.empty() || state == "Z") << "pid " << pid << " is in state " << state;
  }
}

}  // namespace
