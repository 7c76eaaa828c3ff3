#include "reloc/node/event_watchdog.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <thread>

namespace reloc::dds {
namespace {

using namespace std::chrono_literals;

TEST(EventWatchdog, FiresOnceWhenSignsOfLifeStopAfterTheFirst) {
  std::atomic<int> fired{0};
  std::atomic<double> silent{0.0};
  EventWatchdog watchdog("p", 0.2, [&](double s) {
    silent = s;
    ++fired;
  });
  watchdog.Pulse();
  std::this_thread::sleep_for(700ms);
  EXPECT_EQ(fired.load(), 1);
  EXPECT_GT(silent.load(), 0.2);
  EXPECT_TRUE(watchdog.fired());
}

TEST(EventWatchdog, NeverFiresWhileSignsOfLifeKeepComing) {
  std::atomic<int> fired{0};
  EventWatchdog watchdog("p", 1.0, [&](double) { ++fired; });
  for (int i = 0; i < 75; ++i) {
    watchdog.Pulse();
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(fired.load(), 0);
  EXPECT_FALSE(watchdog.fired());
}

TEST(EventWatchdog, IsNotArmedBeforeTheFirstSignOfLife) {
  // A participant that never wrote has no deadline timers running: silence means nothing.
  std::atomic<int> fired{0};
  EventWatchdog watchdog("p", 0.1, [&](double) { ++fired; });
  std::this_thread::sleep_for(400ms);
  EXPECT_EQ(fired.load(), 0);
}

TEST(EventWatchdog, APauseOfTheWholeProcessIsNotASilence) {
  // SIGSTOP stops the watchdog's thread too: on SIGCONT it must not count the pause.
  std::atomic<int> fired{0};
  EventWatchdog watchdog("p", 1.5, [&](double) { ++fired; });
  watchdog.Pulse();
  const pid_t child = fork();
  if (child == 0) {
    // The child has only this thread: nothing to watch. Stop the parent for 3 s.
    kill(getppid(), SIGSTOP);
    sleep(3);
    kill(getppid(), SIGCONT);
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  watchdog.Pulse();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(fired.load(), 0);
}

TEST(EventWatchdog, ZeroSecondsIsOff) {
  std::atomic<int> fired{0};
  EventWatchdog watchdog("p", 0.0, [&](double) { ++fired; });
  watchdog.Pulse();
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(fired.load(), 0);
}

TEST(EventWatchdog, TheEnvironmentSetsTheLimitAndABadValueKeepsTheDefault) {
  unsetenv("RELOC_DDS_WATCHDOG_S");
  EXPECT_EQ(EventWatchdog::StallSFromEnvironment(), kDefaultStallS);
  setenv("RELOC_DDS_WATCHDOG_S", "0", 1);
  EXPECT_EQ(EventWatchdog::StallSFromEnvironment(), 0.0);
  setenv("RELOC_DDS_WATCHDOG_S", "40", 1);
  EXPECT_EQ(EventWatchdog::StallSFromEnvironment(), 40.0);
  for (const char* bad : {"-1", "soon", "5s", ""}) {
    setenv("RELOC_DDS_WATCHDOG_S", bad, 1);
    EXPECT_EQ(EventWatchdog::StallSFromEnvironment(), kDefaultStallS) << bad;
  }
  unsetenv("RELOC_DDS_WATCHDOG_S");
}

}  // namespace
}  // namespace reloc::dds
