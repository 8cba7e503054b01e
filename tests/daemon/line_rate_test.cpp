// LineRate: the serial line's rate through SetBaudrate switches — reopen at the new rate,
// fall back when the device is not heard there, and no endless switching.
#include <gtest/gtest.h>

#include <string>

#include "daemon/line_rate.hpp"

namespace rimu {
namespace {

session::SessionError error_at(session::SessionStep step, session::FailureKind kind) {
  session::SessionError e;
  e.step = step;
  e.kind = kind;
  return e;
}

const session::SessionError unheard = error_at(session::SessionStep::go_to_config, session::FailureKind::timeout);

TEST(LineRate, SwitchesAndStaysAtTheNewRateOnceMeasuring) {
  LineRate r(115200, 921600, true);
  EXPECT_EQ(r.line_baud(), 115200u);
  EXPECT_EQ(r.set_baud(), 921600u);
  std::string why;
  ASSERT_TRUE(r.switched(921600, why)) << why;
  EXPECT_EQ(r.line_baud(), 921600u);  // the next session runs at 921600 and skips SetBaudrate
  r.measuring();
  // The link is lost and comes back: still at 921600; another rate's failure changes nothing.
  EXPECT_EQ(r.failed(error_at(session::SessionStep::go_to_measurement, session::FailureKind::device_error)), "");
  EXPECT_EQ(r.line_baud(), 921600u);
}

TEST(LineRate, NotHeardAtTheNewRateFallsBackAndStopsSwitchingAfterTwoTries) {
  LineRate r(115200, 921600, true);
  std::string why;
  for (int i = 1; i <= LineRate::max_switches; ++i) {
    EXPECT_EQ(r.set_baud(), 921600u) << "switch " << i;
    ASSERT_TRUE(r.switched(921600, why));
    const std::string note = r.failed(unheard);
    EXPECT_NE(note.find("no answer at 921600 baud"), std::string::npos) << note;
    EXPECT_EQ(r.line_baud(), 115200u);
  }
  EXPECT_EQ(r.set_baud(), 0u) << "still switching after " << LineRate::max_switches << " acked switches";
  EXPECT_EQ(r.failed(unheard), "");  // nothing left to try: the ordinary retries at 115200
  EXPECT_EQ(r.line_baud(), 115200u);
}

TEST(LineRate, NotHeardAtTheConfiguredRateTriesTheSetBaudRate) {
  LineRate r(115200, 921600, true);
  const std::string note = r.failed(unheard);
  EXPECT_NE(note.find("trying 921600 baud"), std::string::npos) << note;
  EXPECT_EQ(r.line_baud(), 921600u);
  r.failed(unheard);  // not there either: back to the configured rate, and so on
  EXPECT_EQ(r.line_baud(), 115200u);
  EXPECT_EQ(r.set_baud(), 921600u);
}

TEST(LineRate, ARefusedSetBaudrateIsNotAskedAgain) {
  LineRate r(115200, 921600, true);
  const std::string note = r.failed(error_at(session::SessionStep::set_baudrate, session::FailureKind::device_error));
  EXPECT_NE(note.find("refused SetBaudrate 921600"), std::string::npos) << note;
  EXPECT_EQ(r.set_baud(), 0u);
  EXPECT_EQ(r.line_baud(), 115200u);
}

TEST(LineRate, ALinkWithoutARateNeverSwitches) {
  LineRate r(115200, 921600, false);  // tcp / rfcomm
  EXPECT_EQ(r.line_baud(), 0u);
  EXPECT_EQ(r.set_baud(), 0u);
  std::string why;
  EXPECT_FALSE(r.switched(921600, why));
  EXPECT_NE(why.find("not a serial line"), std::string::npos) << why;
  EXPECT_EQ(r.failed(unheard), "");
}

TEST(LineRate, WithoutSetBaudNothingChanges) {
  LineRate r(921600, 0, true);
  EXPECT_EQ(r.set_baud(), 0u);
  EXPECT_EQ(r.failed(unheard), "");
  EXPECT_EQ(r.line_baud(), 921600u);
}

}  // namespace
}  // namespace rimu
