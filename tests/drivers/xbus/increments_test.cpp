// DeltaQ / DeltaV as interval means: the rotation vector of a quaternion, and the stream
// decoder's samples with device.inertial = increments.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "drivers/xbus/increments.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/stream_decoder.hpp"
#include "tests/drivers/xbus/xbus_test_support.hpp"
#include "tests/support/capturing_stream_sink.hpp"

namespace rimu::xbus {
namespace {

using test::Bytes;

/// The unit quaternion (w, x, y, z) of a rotation by `angle` about `axis` (unit).
Eigen::Vector4d quaternion(const Eigen::Vector3d& axis, double angle) {
  Eigen::Vector4d q;
  q << std::cos(angle / 2), axis * std::sin(angle / 2);
  return q;
}

using IncrementRecorder = rimu::test::CapturingStreamSink;

/// One MTData2 with the increments of a constant rate `w` and a specific force `f` fixed
/// outside the sensor over `dt`, DeltaV in the interval's start frame (f·dt; float64 items, so
/// the values come back to 1e-15), optionally with rates as well.
void append_increments(Bytes& out, std::uint16_t counter, std::uint32_t stf, const Eigen::Vector3d& w,
                       const Eigen::Vector3d& f, double dt, bool with_rates = false) {
  Mtdata2Writer m;
  m.add_u16(xdi::packet_counter, counter).add_u32(xdi::sample_time_fine, stf);
  m.add_vector(xdi::delta_v, f * dt, Precision::float64);
  m.add_vector4(xdi::delta_q, quaternion(w.normalized(), w.norm() * dt), Precision::float64);
  if (with_rates) m.add_vector(xdi::acceleration, {1, 2, 3}).add_vector(xdi::rate_of_turn, {4, 5, 6});
  m.add_u32(xdi::status_word, 0x3);
  m.append_frame_to(out);
}

const Eigen::Vector3d rate{0.3, -0.2, 2.617993877991494};  // 150 °/s about z, plus a tilt
const Eigen::Vector3d force{0.05, -0.1, 9.80665};

/// A specific force fixed outside the sensor, whose components in the sensor frame at an
/// interval's start are `f`, as the sensor sees it from the interval's middle while turning
/// at `w` for `dt` (C_{S(mid)}^{S(start)} = exp(w·dt/2): its transpose turns f).
Eigen::Vector3d seen_from_mid(const Eigen::Vector3d& f, const Eigen::Vector3d& w, double dt) {
  return Eigen::AngleAxisd(-0.5 * w.norm() * dt, w.normalized()) * f;
}

TEST(RotationVector, AngleAndAxisOfAUnitQuaternion) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (double angle : {0.0, 1e-12, 1e-6, 0.0261799, 1.0, 3.0}) {
    const auto v = rotation_vector(quaternion(axis, angle));
    ASSERT_TRUE(v) << angle;
    EXPECT_NEAR((*v - axis * angle).norm(), 0.0, 1e-15 + 1e-14 * angle) << angle;
    // −q is the same rotation
    const auto m = rotation_vector(-quaternion(axis, angle));
    ASSERT_TRUE(m);
    EXPECT_NEAR((*m - axis * angle).norm(), 0.0, 1e-15 + 1e-14 * angle) << angle;
  }
  // A tiny rotation keeps its relative precision (no 1 − cos cancellation).
  const auto tiny = rotation_vector(quaternion(axis, 1e-12));
  EXPECT_NEAR(tiny->norm() / 1e-12, 1.0, 1e-9);
}

TEST(RotationVector, RejectsNonFiniteAndFarFromUnit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(rotation_vector(Eigen::Vector4d(nan, 0, 0, 0)));
  EXPECT_FALSE(rotation_vector(Eigen::Vector4d(1, inf, 0, 0)));
  EXPECT_FALSE(rotation_vector(Eigen::Vector4d(1.01, 0, 0, 0)));
  EXPECT_FALSE(rotation_vector(Eigen::Vector4d(0, 0, 0, 0)));
  EXPECT_TRUE(rotation_vector(Eigen::Vector4d(1.0 + 5e-4, 0, 0, 0)));  // float32 rounding passes
}

TEST(StreamDecoder, IncrementsGiveTheIntervalMeans) {
  Bytes stream;
  for (std::uint16_t i = 0; i < 5; ++i) append_increments(stream, i, 50000 + 100u * i, rate, force, 0.01);
  IncrementRecorder r;
  StreamDecoder d(r, {.inertial = InertialInput::increments, .deltav_frame = DeltaVFrame::start,
                       .nominal_interval_s = 0.01});
  d.feed(stream);
  ASSERT_EQ(r.samples.size(), 5u);
  for (const ImuSample& s : r.samples) {
    EXPECT_NEAR((s.gyr - rate).norm(), 0.0, 1e-12);
    EXPECT_NEAR((s.acc - seen_from_mid(force, rate, 0.01)).norm(), 0.0, 1e-12);
    EXPECT_EQ(s.kind, SampleKind::increments);
    EXPECT_EQ(s.status, 0x3u);
  }
  EXPECT_EQ(r.samples[4].t_ns, 5'040'000'000);
  EXPECT_EQ(r.samples[4].counter, 4u);
  EXPECT_EQ(d.counters().samples, 5u);
  EXPECT_EQ(d.counters().mtdata2_errors, 0u);
}

TEST(StreamDecoder, Float32IncrementsAsTheMti1SendsThemLoseNothingThatMatters) {
  // The MTi-1 sends float32: at 150 °/s and 100 Hz the rounding of DeltaQ costs ~1e-7 of the
  // rate (the gyro's noise in one 10 ms sample is ~0.05 °/s = 9e-4 rad/s).
  Bytes stream;
  for (std::uint16_t i = 0; i < 3; ++i) {
    Mtdata2Writer m;
    m.add_u16(xdi::packet_counter, i).add_u32(xdi::sample_time_fine, 100u * i);
    m.add_vector(xdi::delta_v, force * 0.01);
    m.add_vector4(xdi::delta_q, quaternion(rate.normalized(), rate.norm() * 0.01));
    m.append_frame_to(stream);
  }
  IncrementRecorder r;
  StreamDecoder d(r, {.inertial = InertialInput::increments, .deltav_frame = DeltaVFrame::start});
  d.feed(stream);
  ASSERT_EQ(r.samples.size(), 3u);
  const Eigen::Vector3d mid = seen_from_mid(force, rate, 0.01);
  for (const ImuSample& s : r.samples) {
    EXPECT_LT((s.gyr - rate).norm(), 2e-6);  // rad/s
    EXPECT_LT((s.acc - mid).norm(), 2e-6);  // m/s², float32 of 0.098 m/s over 10 ms
  }
  std::printf("float32 DeltaQ/DeltaV at 100 Hz: |gyr error| %.2e rad/s, |acc error| %.2e m/s^2\n",
              (r.samples[1].gyr - rate).norm(), (r.samples[1].acc - mid).norm());
}

TEST(StreamDecoder, TheIntervalIsTheSampleTimeFineStepAndALossKeepsTheLastOne) {
  // 50 Hz from the device, the nominal interval 10 ms: the first sample (no step yet) is
  // divided by the nominal interval, then by the 20 ms step; across the lost counter 2
  // (a 40 ms step) the 20 ms step is kept: the device integrates over its own interval.
  Bytes stream;
  append_increments(stream, 0, 1000, rate, force, 0.02);
  append_increments(stream, 1, 1200, rate, force, 0.02);
  append_increments(stream, 3, 1600, rate, force, 0.02);
  append_increments(stream, 4, 1800, rate, force, 0.02);
  IncrementRecorder r;
  StreamDecoder d(r, {.inertial = InertialInput::increments, .deltav_frame = DeltaVFrame::start,
                       .nominal_interval_s = 0.01});
  d.feed(stream);
  ASSERT_EQ(r.samples.size(), 4u);
  // The half turn into the mid frame is DeltaQ's own (0.02 s of turning), whatever dt divides.
  const Eigen::Vector3d mid = seen_from_mid(force, rate, 0.02);
  EXPECT_NEAR((r.samples[0].gyr - 2 * rate).norm(), 0.0, 1e-12);
  EXPECT_NEAR((r.samples[0].acc - 2 * mid).norm(), 0.0, 1e-12);
  for (int i = 1; i < 4; ++i) {
    EXPECT_NEAR((r.samples[i].gyr - rate).norm(), 0.0, 1e-12) << i;
    EXPECT_NEAR((r.samples[i].acc - mid).norm(), 0.0, 1e-12) << i;
  }
  EXPECT_EQ(d.counters().lost_samples, 1u);
}

TEST(StreamDecoder, DeviceInertialChoosesWhenAFrameHasBoth) {
  Bytes stream;
  append_increments(stream, 0, 100, rate, force, 0.01, true);
  for (InertialInput in : {InertialInput::rates, InertialInput::increments}) {
    IncrementRecorder r;
    StreamDecoder d(r, {.inertial = in, .deltav_frame = DeltaVFrame::start});
    d.feed(stream);
    ASSERT_EQ(r.samples.size(), 1u) << to_string(in);
    if (in == InertialInput::rates) {
      EXPECT_EQ(r.samples[0].acc, Eigen::Vector3d(1, 2, 3));
      EXPECT_EQ(r.samples[0].gyr, Eigen::Vector3d(4, 5, 6));
      EXPECT_EQ(r.samples[0].kind, SampleKind::rates);
    } else {
      EXPECT_NEAR((r.samples[0].gyr - rate).norm(), 0.0, 1e-12);
      EXPECT_NEAR((r.samples[0].acc - seen_from_mid(force, rate, 0.01)).norm(), 0.0, 1e-12);
      EXPECT_EQ(r.samples[0].kind, SampleKind::increments);
    }
  }
}

TEST(StreamDecoder, EitherDeltaVFrameGivesTheForceSeenFromTheIntervalsMiddle) {
  // The same physical increment written in the start frame and in the end frame
  // (v_end = C_{S(start)}^{S(end)}·v_start): decoded with the matching setting both are the
  // force seen from the mid frame; decoded with the other setting it is 1.5° off (a whole
  // interval's turn at 150 °/s and 100 Hz).
  const double dt = 0.01;
  const Eigen::Vector3d v_start = force * dt;
  const Eigen::Vector3d v_end = Eigen::AngleAxisd(-rate.norm() * dt, rate.normalized()) * v_start;
  const Eigen::Vector3d mid = seen_from_mid(force, rate, dt);
  for (DeltaVFrame written : {DeltaVFrame::start, DeltaVFrame::end}) {
    Mtdata2Writer m;
    m.add_u32(xdi::sample_time_fine, 100).add_vector(xdi::delta_v, written == DeltaVFrame::start ? v_start : v_end,
                                                     Precision::float64);
    m.add_vector4(xdi::delta_q, quaternion(rate.normalized(), rate.norm() * dt), Precision::float64);
    Bytes stream;
    m.append_frame_to(stream);
    for (DeltaVFrame read : {DeltaVFrame::start, DeltaVFrame::end}) {
      IncrementRecorder r;
      StreamDecoder d(r, {.inertial = InertialInput::increments, .deltav_frame = read, .nominal_interval_s = dt});
      d.feed(stream);
      ASSERT_EQ(r.samples.size(), 1u);
      const double off = (r.samples[0].acc - mid).norm();
      if (read == written) {
        EXPECT_NEAR(off, 0.0, 1e-12) << to_string(read);
      } else {  // a whole interval's turn off: |R(α/2)f − R(−α/2)f| = 2·sin(|α|/2)·|ŵ × f|
        const double whole = 2.0 * std::sin(0.5 * rate.norm() * dt) * rate.normalized().cross(force).norm();
        EXPECT_NEAR(off, whole, 1e-12) << to_string(read);
      }
    }
  }
}

TEST(StreamDecoder, BadIncrementsAreCountedErrorsAndMissingOnesSayWhatToSet) {
  Bytes stream;
  Mtdata2Writer m;
  m.add_u32(xdi::sample_time_fine, 100)
      .add_vector(xdi::delta_v, force * 0.01)
      .add_vector4(xdi::delta_q, Eigen::Vector4d(1.2, 0, 0, 0));  // not a unit quaternion
  m.append_frame_to(stream);
  m.clear();
  m.add_u32(xdi::sample_time_fine, 200)
      .add_vector(xdi::delta_v, Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0))
      .add_vector4(xdi::delta_q, Eigen::Vector4d(1, 0, 0, 0));
  m.append_frame_to(stream);
  m.clear();
  m.add_u32(xdi::sample_time_fine, 300).add_vector(xdi::delta_v, force * 0.01);  // no DeltaQ
  m.append_frame_to(stream);
  m.clear();
  m.add_u32(xdi::sample_time_fine, 400).add_vector(xdi::acceleration_hr, force);
  m.add_vector(xdi::rate_of_turn_hr, rate);  // HR: point values, not taken for increments
  m.append_frame_to(stream);
  append_increments(stream, 0, 500, rate, force, 0.01);
  {
    IncrementRecorder r;
    StreamDecoder d(r, {.inertial = InertialInput::increments});
    d.feed(stream);
    ASSERT_EQ(r.samples.size(), 1u);
    EXPECT_NEAR((r.samples[0].gyr - rate).norm(), 0.0, 1e-12);
    EXPECT_EQ(d.counters().mtdata2_errors, 2u);
    EXPECT_EQ(d.counters().no_motion, 2u);
    ASSERT_EQ(r.rejected.size(), 4u);
    EXPECT_EQ(r.rejected[0], "MTData2 DeltaQ is not a finite unit quaternion");
    EXPECT_EQ(r.rejected[1], "MTData2 DeltaV is not finite");
    EXPECT_EQ(r.rejected[2], "MTData2 without DeltaQ (device.inertial: increments)");
    EXPECT_EQ(r.rejected[3], "MTData2 without DeltaQ (device.inertial: increments)");
  }
  {  // rates: the increments alone are not read, and the reason says what to set
    IncrementRecorder r;
    StreamDecoder d(r, {.inertial = InertialInput::rates});
    d.feed(stream);
    ASSERT_EQ(r.samples.size(), 1u);  // the HR frame
    EXPECT_EQ(d.counters().mtdata2_errors, 0u);
    ASSERT_FALSE(r.rejected.empty());
    EXPECT_NE(r.rejected[0].find("set device.inertial to \"increments\""), std::string::npos) << r.rejected[0];
  }
}

}  // namespace
}  // namespace rimu::xbus
