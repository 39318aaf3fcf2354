// Simulation::advance(): an interval whose step breaks the Courant limit is taken again in halves (adaptive
// settings), counted as one step, with body particles moving at the velocity they hold; without adaptive
// settings, or below min_dt, the run stops with the diagnosis.
#include "mpsfem/fluid/simulation.hpp"

#include <gtest/gtest.h>

namespace mpsfem::fluid {
namespace {

constexpr double kSpacing = 0.01, kInterval = 1e-3;

// A fluid particle in free flight at 6 m/s (Courant 0.6 at 1e-3 s, 0.3 at half, 0.15 at a quarter: limit 0.2)
// and, far from it, one particle of a moving body.
Simulation flight(bool adaptive, double min_dt) {
  FluidSettings settings;
  settings.spacing = kSpacing;
  settings.ppe_solver = "cg-jacobi";
  settings.time.dt = kInterval;
  settings.time.adaptive = adaptive;
  settings.time.min_dt = min_dt;
  Particles p;
  p.add({0.0, 0.0}, Kind::Fluid);
  p.velocity[0] = {6.0, 0.0};
  p.add({1.0, 0.0}, Kind::Wall);
  p.velocity[1] = {0.5, -0.25};
  return Simulation(settings, std::move(p));
}

TEST(Advance, BrokenCourantLimitTakesTheIntervalInHalves) {
  Simulation sim = flight(true, 1e-7);
  const StepReport report = sim.advance(kInterval);
  EXPECT_EQ(report.pieces, 4);
  EXPECT_NE(report.retry_reason.find("Courant"), std::string::npos) << report.retry_reason;
  EXPECT_EQ(sim.steps(), 1);
  EXPECT_NEAR(sim.time(), kInterval, 1e-15);
  EXPECT_NEAR(report.dt, kInterval, 1e-15);
  const Particles& p = sim.particles();
  const int fluid = p.kind[0] == Kind::Fluid ? 0 : 1, wall = 1 - fluid;
  EXPECT_NEAR(p.position[fluid].x(), 6.0 * kInterval, 1e-12);  // nothing acts sideways in free flight
  EXPECT_NEAR(p.position[wall].x(), 1.0 + 0.5 * kInterval, 1e-12);
  EXPECT_NEAR(p.position[wall].y(), -0.25 * kInterval, 1e-12);
}

TEST(Advance, WithoutAdaptiveSettingsOrBelowMinDtTheRunStops) {
  Simulation fixed = flight(false, 1e-7);
  EXPECT_THROW(fixed.advance(kInterval), CourantLimitExceeded);
  Simulation floor = flight(true, 4e-4);  // a quarter of the interval would be needed
  EXPECT_THROW(floor.advance(kInterval), CourantLimitExceeded);
}

}  // namespace
}  // namespace mpsfem::fluid
