// The shared drive of the navigation tests (simulated_drive.hpp): what a test process reads
// back from the shared file is the simulated truth, bit for bit.
#include <gtest/gtest.h>

#include "tests/core/eval/simulated_drive.hpp"

namespace rimu::eval {
namespace {

void expect_same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  for (int k = 0; k < 3; ++k) EXPECT_EQ(a[k], b[k]);
}

TEST(SharedDrive, ReadsBackTheSimulatedTruthBitForBit) {
  const NavTruth made = simulated_drive(50.45, sim::Mounting::lateral, 8.0);
  for (const NavTruth& got : {detail::truth_from_bytes(detail::truth_bytes(made)),
                              shared_simulated_drive(50.45, sim::Mounting::lateral, 8.0)}) {
    ASSERT_EQ(got.t.size(), made.t.size());
    ASSERT_GT(made.t.size(), 700u);
    for (std::size_t i = 0; i < made.t.size(); ++i) {
      EXPECT_EQ(got.t[i], made.t[i]);
      expect_same(got.state[i].pos, made.state[i].pos);
      expect_same(got.state[i].vel, made.state[i].vel);
      for (int k = 0; k < 4; ++k) EXPECT_EQ(got.state[i].att.coeffs()[k], made.state[i].att.coeffs()[k]);
      expect_same(got.w[i], made.w[i]);
      expect_same(got.f[i], made.f[i]);
    }
    ASSERT_EQ(got.dth.size(), made.dth.size());
    ASSERT_EQ(got.dv.size(), made.dv.size());
    for (std::size_t i = 0; i < made.dth.size(); ++i) {
      expect_same(got.dth[i], made.dth[i]);
      expect_same(got.dv[i], made.dv[i]);
    }
    EXPECT_EQ(got.gyro_instability.size(), made.gyro_instability.size());
    EXPECT_EQ(got.earth.omega, made.earth.omega);
    EXPECT_EQ(got.earth.gravity_offset, made.earth.gravity_offset);
    EXPECT_EQ(got.first_moving, made.first_moving);
  }
}

}  // namespace
}  // namespace rimu::eval
