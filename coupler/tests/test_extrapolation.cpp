#include <gtest/gtest.h>

#include "extrapolation.hpp"

using namespace mpsfem::coupler;

// Eq. 21 applied i times from the window start, with the displacement advanced by the
// trapezoidal rule on the velocity, equals the closed form used by the coupler.
TEST(Extrapolation, MatchesTheEquation21Recursion) {
  NodalState start{NodalField(2, 3), NodalField(2, 3), NodalField(2, 3)};
  start.displacement << 0.1, -0.2, 0.01, 0.0, 0.3, -0.02;
  start.velocity << 1.0, 2.0, -0.5, -1.0, 0.0, 0.25;
  start.acceleration << 10.0, -5.0, 3.0, 0.5, 9.81, -1.0;
  const double dt = 2e-4;
  NodalField y = start.displacement, dy = start.velocity;
  for (int i = 1; i <= 50; ++i) {
    const NodalField next_dy = dy + start.acceleration * dt;  // eq. 21, acceleration held at ddy_n
    y += 0.5 * (dy + next_dy) * dt;
    dy = next_dy;
    const NodalKinematics k = extrapolate(start, i * dt);
    EXPECT_NEAR((k.velocity - dy).cwiseAbs().maxCoeff(), 0.0, 1e-12) << "substep " << i;
    EXPECT_NEAR((k.displacement - y).cwiseAbs().maxCoeff(), 0.0, 1e-12) << "substep " << i;
  }
}
