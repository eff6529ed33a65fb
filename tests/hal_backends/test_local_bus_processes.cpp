// The local bus between processes: a child that answers, a peer killed mid-bus (its socket file
// left behind), and two processes that start at the same instant, many times over.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <vector>

#include "local_bus_test_support.hpp"

namespace quv::hal {
namespace {

using testing::receive_within;
using testing::TempRoot;

CanFrame frame(uint32_t id, uint8_t b0) {
  CanFrame f;
  f.id = id;
  f.len = 2;
  f.data[0] = b0;
  f.data[1] = 0x5A;
  return f;
}

// Runs `body` in a child process; its return value is the child's exit status.
template <class Body>
pid_t spawn(Body body) {
  const pid_t pid = fork();
  if (pid == 0) _exit(body());
  return pid;
}

int exit_status(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Waits until `port` has `n` peers (a bound of 5 s guards against a hang).
bool wait_for_peers(LocalBusPort& port, size_t n) {
  for (int i = 0; i < 5000; ++i) {
    if (port.peer_count() == n) return true;
    usleep(1000);
  }
  return false;
}

TEST(LocalBusProcesses, AChildProcessAnswersEveryFrame) {
  TempRoot tmp;
  LocalBusPort parent("child", tmp.options());
  ASSERT_TRUE(parent.ok()) << parent.error();
  const pid_t child = spawn([&tmp] {
    LocalBusPort port("child", tmp.options());
    if (!port.ok()) return 10;
    for (int k = 0; k < 100; ++k) {
      CanFrame f;
      if (!receive_within(port, f)) return 11;
      f.id += 1;  // the answer: ID + 1, the data as received
      if (!port.send(f)) return 12;
    }
    return port.stats().rx_frames == 100 && port.stats().tx_frames == 100 ? 0 : 13;
  });
  ASSERT_TRUE(wait_for_peers(parent, 1));
  for (uint8_t k = 0; k < 100; ++k) {
    ASSERT_TRUE(parent.send(frame(0x100 + 2 * k, k)));
    CanFrame got;
    ASSERT_TRUE(receive_within(parent, got)) << int(k);
    EXPECT_EQ(got.id, 0x101u + 2 * k);
    EXPECT_EQ(got.data[0], k);
    EXPECT_EQ(got.data[1], 0x5A);
  }
  EXPECT_EQ(exit_status(child), 0);
  EXPECT_EQ(parent.stats().rx_overruns, 0u);
}

TEST(LocalBusProcesses, APeerKilledLeavesAStaleFileThatTheSenderRemovesWithoutBlocking) {
  TempRoot tmp;
  LocalBusPort a("killed", tmp.options());
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = spawn([&] {
    LocalBusPort port("killed", tmp.options());
    const char c = port.ok() ? 'y' : 'n';
    if (write(ready[1], &c, 1) != 1) return 1;
    for (;;) pause();  // until SIGKILL: no destructor runs, the socket file stays
  });
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  ASSERT_EQ(c, 'y');
  ASSERT_TRUE(wait_for_peers(a, 1));
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(a.bus_dir())) files.push_back(e.path().string());
  ASSERT_EQ(files.size(), 2u);
  kill(child, SIGKILL);
  EXPECT_EQ(exit_status(child), 128 + SIGKILL);
  for (const std::string& f : files) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  EXPECT_TRUE(a.send(frame(1, 1)));  // finds the connection dead
  EXPECT_TRUE(a.send(frame(2, 2)));  // and then the file stale
  EXPECT_EQ(a.counters().peers_gone, 1u);
  EXPECT_EQ(a.counters().stale_removed, 1u);
  EXPECT_EQ(a.peer_count(), 0u);
  size_t left = 0;
  for (const auto& e : std::filesystem::directory_iterator(a.bus_dir())) left += e.path() != a.socket_path();
  EXPECT_EQ(left, 0u);
  EXPECT_EQ(a.stats().tx_frames, 2u);
  close(ready[0]);
  close(ready[1]);
}

TEST(LocalBusProcesses, TwoProcessesStartingAtOnceFindEachOther) {
  TempRoot tmp;
  for (int round = 0; round < 20; ++round) {
    int gate[2];
    ASSERT_EQ(pipe(gate), 0);
    auto body = [&](uint32_t me, uint32_t other) {
      return [&tmp, gate, me, other] {
        close(gate[1]);
        char c;
        if (read(gate[0], &c, 1) != 0) return 20;  // both wake when the parent closes the gate
        LocalBusPort port("race", tmp.options());
        if (!port.ok()) return 21;
        if (!wait_for_peers(port, 1)) return 22;
        if (!port.send(frame(me, uint8_t(me)))) return 23;
        CanFrame f;
        if (!receive_within(port, f) || f.id != other) return 24;
        // Stay until the other has had ours: a port that leaves early takes nothing with it, but
        // the other would then wait for a peer that is gone.
        if (!port.send(frame(me, 0xFF))) return 25;
        if (!receive_within(port, f) || f.data[0] != 0xFF) return 26;
        return 0;
      };
    };
    const pid_t p1 = spawn(body(1, 2));
    const pid_t p2 = spawn(body(2, 1));
    close(gate[0]);
    close(gate[1]);
    EXPECT_EQ(exit_status(p1), 0) << "round " << round;
    EXPECT_EQ(exit_status(p2), 0) << "round " << round;
    EXPECT_FALSE(std::filesystem::exists(tmp.root() + "/race")) << "the last to leave removes the folder";
  }
}

// One process joins and leaves a bus over and over (the last one out removes the folder) while
// another does the same: a port that finds the folder gone under it makes it again.
TEST(LocalBusProcesses, JoiningWhileTheLastPortLeavesAlwaysOpens) {
  TempRoot tmp;
  auto churn = [&tmp] {
    int failures = 0;
    for (int i = 0; i < 100; ++i) {
      LocalBusPort port("churn", tmp.options());
      failures += !port.ok();
    }
    return failures;
  };
  const pid_t child = spawn([&] { return churn() == 0 ? 0 : 1; });
  EXPECT_EQ(churn(), 0);
  EXPECT_EQ(exit_status(child), 0);
  EXPECT_FALSE(std::filesystem::exists(tmp.root() + "/churn"));
}

}  // namespace
}  // namespace quv::hal
