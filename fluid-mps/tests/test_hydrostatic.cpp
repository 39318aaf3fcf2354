// Water at rest in a tank: pressure against rho g depth, particles stay in, surface stays put,
// volume (particle count, number density) is conserved, with the one scheme of fluid-mps/METHOD.md.
#include "mpsfem/fluid/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace mpsfem::fluid {
namespace {

constexpr double kSpacing = 0.01, kWidth = 0.2, kDepth = 0.2, kGravity = 9.81, kRho = 1000.0;

const char* kCase = R"(
[fluid]
solver = "mps"
spacing = 0.01
[fluid.ppe]
solver = "cg-ic"   # the one this test's figures were measured with
[tank]
width = 0.2
height = 0.3
[[water.blocks]]
x = [0.0, 0.2]
y = [0.0, 0.2]
[time]
end = 1.5
dt = 2e-4
)";

struct Settled {
  std::map<int, double> mean_pressure;  // by band of height l0 (current positions), averaged over the last 0.3 s
  double surface = 0.0;                  // the water level over the same time (see level below)
  double level_min = 1e9, level_max = -1e9;  // the water level after 0.5 s: mean over the l0-wide columns of their top
  double highest_top = -1e9;                 // the highest single particle after 0.5 s (+ l0/2)
  std::size_t fluid_start = 0, fluid_end = 0;
  double density_drift = 0.0;            // largest |mean n / n0 - 1| of interior fluid particles
  Vec2 lowest{1e9, 1e9}, highest{-1e9, -1e9};
};

const Settled& settled() {
  static const Settled result = [] {
    Settled s;
    auto file = cases::CaseFile::parse(kCase, "hydrostatic.toml");
    const Scene scene = read_scene(file);
    Simulation sim(scene.fluid, build_particles(scene));
    s.fluid_start = sim.particles().count(Kind::Fluid);
    std::map<int, std::pair<double, int>> sums;
    double surface_sum = 0.0;
    int surface_count = 0;
    while (sim.time() < scene.end_time - 1e-12) {
      sim.step(sim.next_time_step());
      const Particles& p = sim.particles();
      double top = -1e9, n_sum = 0.0;
      int n_count = 0;
      std::map<int, double> column_top;  // the top particle's centre + l0/2 per column
      const bool averaging = sim.time() > scene.end_time - 0.3;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.kind[i] != Kind::Fluid) continue;
        top = std::max(top, p.position[i].y());
        s.lowest = s.lowest.cwiseMin(p.position[i]);
        s.highest = s.highest.cwiseMax(p.position[i]);
        if (!p.free_surface[i]) {
          n_sum += p.number_density[i];
          ++n_count;
        }
        if (averaging) {
          auto& [sum, count] = sums[static_cast<int>(std::floor(p.position[i].y() / kSpacing))];
          sum += p.pressure[i];
          ++count;
        }
        const double y = p.position[i].y() + 0.5 * kSpacing;
        auto [at, fresh] = column_top.try_emplace(static_cast<int>(std::floor(p.position[i].x() / kSpacing)), y);
        if (!fresh) at->second = std::max(at->second, y);
      }
      double level = 0.0;
      for (const auto& [column, y] : column_top) level += y / static_cast<double>(column_top.size());
      if (averaging) {
        surface_sum += level;
        ++surface_count;
      }
      if (sim.time() > 0.5) {  // after the first settling
        s.level_min = std::min(s.level_min, level);
        s.level_max = std::max(s.level_max, level);
        s.highest_top = std::max(s.highest_top, top + 0.5 * kSpacing);
      }
      s.density_drift = std::max(s.density_drift, std::abs(n_sum / n_count / sim.lattice().n0_number_density - 1.0));
    }
    for (auto& [row, sum_count] : sums) s.mean_pressure[row] = sum_count.first / sum_count.second;
    s.surface = surface_sum / surface_count;
    s.fluid_end = sim.particles().count(Kind::Fluid);
    return s;
  }();
  return result;
}

// h is the depth below the water level measured over the same 0.3 s (the top particles' centres + l0/2: they get
// the surface pressure rho g l0/2), not below the initial level: the stabilised scheme lets the column expand a
// little (level +2.7 mm at 1.5 s), and a particle's pressure is that of the water above it.
TEST(Hydrostatic, PressureMatchesRhoGDepthWithin3Percent) {
  const Settled& s = settled();
  const int rows = static_cast<int>(std::lround(kDepth / kSpacing));
  const double surface = s.surface;
  std::printf("hydrostatic: water level over the last 0.3 s %.5f m (initial %.5f)\n", surface, kDepth);
  double worst = 0.0;
  for (int row = 0; row < rows - 2; ++row) {
    ASSERT_TRUE(s.mean_pressure.count(row)) << "row " << row;
    const double y = (row + 0.5) * kSpacing;
    const double exact = kRho * kGravity * (surface - y);
    const double error = std::abs(s.mean_pressure.at(row) / exact - 1.0);
    worst = std::max(worst, error);
    EXPECT_LT(error, 0.03) << "row " << row << " at y = " << y << ": " << s.mean_pressure.at(row) << " Pa vs " << exact;
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("hydrostatic: worst relative pressure error below the top two rows %.4f (tolerance 0.03)\n", worst);
}

TEST(Hydrostatic, NoParticleLeavesTheTank) {
  const Settled& s = settled();
  EXPECT_EQ(s.fluid_end, s.fluid_start);
  EXPECT_GT(s.lowest.x(), 0.0);
  EXPECT_GT(s.lowest.y(), 0.0);
  EXPECT_LT(s.highest.x(), kWidth);
}

// The surface is the level of the columns' tops; a single particle may sit up to a spacing above its neighbours
// (it still may not leave the water: two spacings).
TEST(Hydrostatic, FreeSurfaceStaysWithinOneSpacing) {
  const Settled& s = settled();
  std::printf("hydrostatic: water level between %.5f and %.5f m after 0.5 s (initial %.5f); highest particle top %.5f\n",
              s.level_min, s.level_max, kDepth, s.highest_top);
  EXPECT_LT(std::abs(s.level_min - kDepth), kSpacing);
  EXPECT_LT(std::abs(s.level_max - kDepth), kSpacing);
  EXPECT_LT(s.highest_top - kDepth, 2.0 * kSpacing);
}

TEST(Hydrostatic, VolumeConservedWithin1Percent) {
  const Settled& s = settled();
  std::printf("hydrostatic: largest drift of mean interior number density %.5f (tolerance 0.01)\n", s.density_drift);
  EXPECT_EQ(s.fluid_end, s.fluid_start);
  EXPECT_LT(s.density_drift, 0.01);
}

// The mean pressure of the fluid in the bottom quarter of the tank.
double bottom_pressure(const Particles& p) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::Fluid && p.position[i].y() < 0.25 * kDepth) {
      sum += p.pressure[i];
      ++count;
    }
  return sum / count;
}

// A step shorter than the one before (a Courant-limited cut, the sliver before an end time) gives the pressure of
// a full step: the source's error terms are measured against the nominal step (PoissonModel::nominal_dt). Before,
// with them divided by the step's own dt, a half step after 0.5 s of settled water gave -8.8 kPa for +1.7 kPa here
// (a quarter step -61 kPa; at l0 = 0.015 m in the 7.5 m tank -19 kPa for +8.9 kPa, a quarter step -160 kPa).
TEST(Hydrostatic, AShorterStepGivesThePressureOfAFullOne) {
  auto file = cases::CaseFile::parse(kCase, "hydrostatic.toml");
  const Scene scene = read_scene(file);
  Simulation sim(scene.fluid, build_particles(scene));
  const double dt = scene.fluid.time.dt;
  while (sim.time() < 0.5) sim.step(dt);
  const Simulation::State settled_state = sim.save();
  sim.step(dt);
  const double full = bottom_pressure(sim.particles());
  const double scale = kRho * kGravity * kDepth;
  for (double fraction : {0.5, 0.25}) {
    sim.restore(settled_state);
    sim.step(fraction * dt);
    const double cut = bottom_pressure(sim.particles());
    std::printf("hydrostatic: bottom-quarter pressure after a step of %.2f dt %.1f Pa, after a full step %.1f Pa\n",
                fraction, cut, full);
    EXPECT_LT(std::abs(cut - full), 0.01 * scale) << "a step of " << fraction << " dt";
    for (int k = 0; k < 20; ++k) sim.step(fraction * dt);  // and it stays there at the shorter step
    const double sustained = bottom_pressure(sim.particles());
    EXPECT_LT(std::abs(sustained - full), 0.03 * scale) << "20 more steps of " << fraction << " dt: " << sustained;
  }
}

}  // namespace
}  // namespace mpsfem::fluid
