// SIGTERM/SIGINT/SIGHUP through a signalfd.
#include "daemon/service/signal_fd.hpp"

#include <gtest/gtest.h>

#include <poll.h>
#include <signal.h>

namespace rimu::service {
namespace {

TEST(SignalFd, ClassifiesServiceSignals) {
  EXPECT_EQ(classify(SIGTERM), ServiceSignal::stop);
  EXPECT_EQ(classify(SIGINT), ServiceSignal::stop);
  EXPECT_EQ(classify(SIGHUP), ServiceSignal::reload);
  EXPECT_FALSE(classify(SIGUSR1).has_value());
}

TEST(SignalFd, DeliversBlockedSignalsAsReadableEvents) {
  SignalFd signals;
  EXPECT_FALSE(signals.read().has_value());  // nothing pending, and non-blocking
  ASSERT_EQ(::raise(SIGHUP), 0);              // blocked: queued for the fd instead of killing us
  ASSERT_EQ(::raise(SIGTERM), 0);
  pollfd p{signals.fd(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 10000), 1);
  // Standard signals come out lowest number first.
  EXPECT_EQ(signals.read(), SIGHUP);
  EXPECT_EQ(signals.read(), SIGTERM);
  EXPECT_FALSE(signals.read().has_value());
}

TEST(SignalFd, RestoresTheMask) {
  sigset_t before;
  ASSERT_EQ(::pthread_sigmask(SIG_BLOCK, nullptr, &before), 0);
  ASSERT_EQ(sigismember(&before, SIGHUP), 0);
  {
    SignalFd signals;
    sigset_t during;
    ::pthread_sigmask(SIG_BLOCK, nullptr, &during);
    EXPECT_EQ(sigismember(&during, SIGHUP), 1);
  }
  sigset_t after;
  ::pthread_sigmask(SIG_BLOCK, nullptr, &after);
  EXPECT_EQ(sigismember(&after, SIGHUP), 0);
}

}  // namespace
}  // namespace rimu::service
