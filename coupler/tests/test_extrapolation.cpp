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

// The implicit scheme's substep curve: a cubic in time is reproduced exactly (value and rate),
// so the curve meets the window's start and the iterate's end state with no jump.
TEST(Interpolation, ReproducesACubicAndMeetsBothEnds) {
  const double window = 0.01;
  auto cubic = [](double t) { return NodalField(NodalField::Constant(1, 3, 0.2 - 3.0 * t + 40.0 * t * t - 900.0 * t * t * t)); };
  auto rate = [](double t) { return NodalField(NodalField::Constant(1, 3, -3.0 + 80.0 * t - 2700.0 * t * t)); };
  const NodalKinematics start{cubic(0.0), rate(0.0)};
  const NodalKinematics end{cubic(window), rate(window)};
  for (double t : {0.0, 0.001, 0.0037, 0.005, 0.0099, 0.01}) {
    const NodalKinematics k = interpolate(start, end, t, window);
    EXPECT_NEAR((k.displacement - cubic(t)).cwiseAbs().maxCoeff(), 0.0, 1e-14) << "t = " << t;
    EXPECT_NEAR((k.velocity - rate(t)).cwiseAbs().maxCoeff(), 0.0, 1e-12) << "t = " << t;
  }
}
