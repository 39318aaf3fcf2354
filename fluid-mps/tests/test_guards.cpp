// The fluid's guards (time_step.hpp): each trips on what it watches and names the step, the time, the particle and
// the key that sets it, so that a stopped run says why (issue 33). The coupled run's guards on the interface
// residual are in tests/integration/test_unconverged_windows.py.
#include "mpsfem/fluid/time_step.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

namespace mpsfem::fluid {
namespace {

const TimeStepControl kControl{1e-3, false, 0.2, 10.0, 1e-7, 1e-3};
constexpr double kSpacing = 0.01;

Particles two_particles() {
  Particles p;
  p.add({0.0, 0.0}, Kind::Fluid);
  p.add({0.01, 0.0}, Kind::Wall);
  return p;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}

void expect_in(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

TEST(Guards, AStillParticleSetPasses) {
  const Particles p = two_particles();
  EXPECT_EQ(message_of([&] { check_particles(kControl, p, kSpacing, 1e-3, 7, 0.007); }), "");
  EXPECT_EQ(message_of([&] { check_pressure_residual(kControl, 1e-6, 12, "cg-amg", 7, 0.007); }), "");
}

TEST(Guards, ANotFiniteVelocityStopsTheRunNamingTheParticle) {
  Particles p = two_particles();
  p.velocity[0].y() = std::numeric_limits<double>::quiet_NaN();
  const std::string m = message_of([&] { check_particles(kControl, p, kSpacing, 1e-3, 7, 0.007); });
  expect_in(m, "step 7, t = 0.007 s");
  expect_in(m, "particle 0 (fluid");
  expect_in(m, "is not finite");
}

TEST(Guards, AParticleFasterThanMaxSpeedStopsTheRun) {
  Particles p = two_particles();
  p.velocity[0] = {11.0, 0.0};
  const std::string m = message_of([&] { check_particles(kControl, p, kSpacing, 1e-5, 3, 0.5); });
  expect_in(m, "moves at 11 m/s, above the safe speed 10 m/s ([fluid] max_speed)");
}

TEST(Guards, TheCourantLimitIsItsOwnErrorSoThatAnAdaptiveStepCanRetry) {
  Particles p = two_particles();
  p.velocity[0] = {3.0, 0.0};  // C = 3 * 1e-3 / 0.01 = 0.3 > 0.2
  try {
    check_particles(kControl, p, kSpacing, 1e-3, 3, 0.5);
    FAIL() << "no error";
  } catch (const CourantLimitExceeded& e) {
    expect_in(e.what(), "Courant number 0.3 > limit 0.2");
    expect_in(e.what(), "[fluid] adaptive_time_step = true");
  }
}

TEST(Guards, AnUntrustedOrNotFinitePressureResidualStopsTheRun) {
  const std::string high = message_of([&] { check_pressure_residual(kControl, 0.5, 500, "cg-amg", 9, 0.01); });
  expect_in(high, "step 9, t = 0.01 s: the pressure solve (cg-amg) ended at relative residual 0.5 after 500 iterations");
  const std::string nan = message_of(
      [&] { check_pressure_residual(kControl, std::numeric_limits<double>::quiet_NaN(), 3, "cg-ic", 9, 0.01); });
  expect_in(nan, "relative residual nan");
}

}  // namespace
}  // namespace mpsfem::fluid
