// `staygo vehicle` as a subprocess on an ephemeral 127.0.0.1 port: it prints where it listens,
// answers a GCS, and stops by itself (--duration) or on SIGTERM.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "mavlink/transport.hpp"

namespace staygo::vehicle {

using namespace staygo::mavlink;  // NOLINT(google-build-using-namespace)
namespace {

TEST(VehicleCli, ServesOverTcpAndStopsOnSigterm) {
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    dup2(out[1], 1);
    close(out[0]);
    execl(STAYGO_BINARY, STAYGO_BINARY, "vehicle", "--listen", "tcp:127.0.0.1:0", "--speedup", "20",
          "--duration", "20", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  FILE* f = fdopen(out[0], "r");
  char line[256] = {};
  ASSERT_NE(fgets(line, sizeof line, f), nullptr);
  const std::string text = line;  // "staygo vehicle: listening on tcp:127.0.0.1:PORT (...)"
  const size_t at = text.find("tcp:");
  ASSERT_NE(at, std::string::npos) << text;
  const std::string url = text.substr(at, text.find(' ', at) - at);

  auto link = open_link(url, LinkMode::connect);
  ASSERT_TRUE(link) << link.error().message;
  Connection gcs(std::move(*link), 255, 190);
  ASSERT_TRUE(gcs.send(SetMode{1, mode_flag::custom_mode_enabled, copter_mode::guided}));
  bool acked = false, guided_heartbeat = false;
  for (int i = 0; i < 500 && !(acked && guided_heartbeat); ++i) {  // at most ~5 s
    auto fr = gcs.receive(10);
    ASSERT_TRUE(fr) << fr.error().message;
    if (!*fr) continue;
    auto m = decode(**fr);
    if (!m) continue;
    if (auto* a = std::get_if<CommandAck>(&*m))
      acked |= a->command == SetMode::kId && a->result == 0;
    if (auto* hb = std::get_if<Heartbeat>(&*m))
      guided_heartbeat |= hb->custom_mode == copter_mode::guided && (*fr)->sysid == 1;
  }
  EXPECT_TRUE(acked);
  EXPECT_TRUE(guided_heartbeat);
  kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  fclose(f);
}

TEST(VehicleCli, BadListenIsInputError) {
  const std::string cmd = std::string(STAYGO_BINARY) + " vehicle --listen tcp:nowhere 2>/dev/null";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
}

}  // namespace
}  // namespace staygo::vehicle
