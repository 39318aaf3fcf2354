// A short, coarse numerical wave tank: the piston paddle makes Biesel's wave height at a gauge
// 1 m from the paddle, and the sponge layer takes most of it out before the end wall.
//
// The paper's tank (section 3.1) is 7.5 m long with the plate's gauge at 3.5 m; this one is cut
// to 3 m (gauge at 1 m, past the paddle's evanescent modes, about 0.45 wavelengths; sponge
// 1.5 m) and l0 = 0.05 m (21 rows of water, H = 3 l0) so a few periods run in under a minute.
// The fluid is the wave cases' (offset-free gradient, pair stabilisation, shifting: CASE.md,
// eighth pass); the PPE solver is cg-ic, with which the figures below were measured. The time step
// adapts (at most 2e-3 s).
// The wave height is the first harmonic fitted at the wave frequency over the window, which
// splashes disturb less than crest-to-trough readings. Linear theory with the paddle's evanescent
// modes gives 0.152 m at 1 m (0.15 m far from the paddle); the test allows 15% (runs with cg-ic and
// cg-amg gave 0.139 and 0.147 m: the surface is chaotic to the last bit). A stroke twice
// Biesel's fails the height, no sponge (the end wall reflects, the gauge at it reads a standing wave
// of about twice the incident height) fails the end-wall check, which allows half the incident height.
#include "mpsfem/fluid/scene.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace mpsfem::fluid {
namespace {

constexpr double kHeight = 0.15, kPeriod = 1.2, kDepth = 1.05;
constexpr double kWindowStart = 3.6, kEnd = 7.0;  // s: full amplitude at the gauge, before any reflection returns

const char* kCase = R"(
[fluid]
solver = "mps"
spacing = 0.05
adaptive_time_step = true
[fluid.ppe]
solver = "cg-ic"
[tank]
width = 3.0
height = 1.5
[[water.blocks]]
x = [0.0, 3.0]
y = [0.0, 1.05]
[wavemaker]
type = "piston"
height = 0.15
period = 1.2
[sponge]
length = 1.5
damping = 10.0
[[probes]]
name = "gauge"
type = "level"
x = 1.0
[[probes]]
name = "end_wall"
type = "level"
x = 2.9
[time]
end = 7.0
dt = 2e-3
)";

// Least-squares fit of a + b sin(w t) + c cos(w t) to the elevation samples, each weighted by its time
// step (splashes shorten the adaptive step): returns 2 sqrt(b^2 + c^2).
struct HarmonicFit {
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  void add(double t, double eta, double weight) {
    const double w = 2.0 * std::numbers::pi / kPeriod;
    const Eigen::Vector3d basis(1.0, std::sin(w * t), std::cos(w * t));
    normal += weight * basis * basis.transpose();
    rhs += weight * eta * basis;
  }
  double height() const {
    const Eigen::Vector3d c = normal.ldlt().solve(rhs);
    return 2.0 * std::hypot(c[1], c[2]);
  }
};

TEST(WaveTank, GaugeSeesBieselsHeightAndTheSpongeAbsorbs) {
  auto file = cases::CaseFile::parse(kCase, "wave_tank_coarse.toml");
  const Scene scene = read_scene(file);
  Simulation sim(scene.fluid, build_particles(scene));
  HarmonicFit gauge, end_wall;
  while (sim.time() < kEnd - 1e-12) {
    const double dt = sim.step(sim.next_time_step()).dt;
    if (sim.time() < kWindowStart) continue;
    const double re = sim.radii().number_density, l0 = scene.fluid.spacing;
    gauge.add(sim.time(), measure(scene.probes[0], sim.particles(), l0, re) - kDepth, dt);
    end_wall.add(sim.time(), measure(scene.probes[1], sim.particles(), l0, re) - kDepth, dt);
  }
  std::printf("wave height at 1.0 m: %.4f m (Biesel's target %.4f m); at the end wall: %.4f m\n", gauge.height(), kHeight,
              end_wall.height());
  EXPECT_NEAR(gauge.height(), kHeight, 0.15 * kHeight);
  EXPECT_LT(end_wall.height(), 0.5 * gauge.height());
}

}  // namespace
}  // namespace mpsfem::fluid
