// Issue 29, criterion 7 (the hydrostatic part): water at rest keeps its volume. The tank of test_hydrostatic
// (0.2 m x 0.2 m of water, l0 = 0.01 m, dt = 2e-4 s) run for 5 s: the water level, the mean over the l0-wide
// columns of their top particle's centre + l0/2, averaged over the last 0.5 s, must lie within 1 mm of the initial
// 0.2 m. The run is chaotic: starts that differ by round-off end up to half a millimetre apart (the scheme as it
// was on 2026-12-25: +0.90 / +1.41 / +1.24 mm from three starts), so the level must hold from the lattice start and
// from two starts whose fluid particles are moved by at most 1e-6 l0.
#include "mpsfem/fluid/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

namespace mpsfem::fluid {
namespace {

constexpr double kSpacing = 0.01, kDepth = 0.2, kEnd = 5.0, kWindow = 0.5;

const char* kCase = R"(
[fluid]
solver = "mps"
spacing = 0.01
[tank]
width = 0.2
height = 0.3
[[water.blocks]]
x = [0.0, 0.2]
y = [0.0, 0.2]
[time]
end = 5.0
dt = 2e-4
)";

double water_level(const Particles& p) {
  std::map<int, double> column_top;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::Fluid) continue;
    const double y = p.position[i].y() + 0.5 * kSpacing;
    auto [at, fresh] = column_top.try_emplace(static_cast<int>(std::floor(p.position[i].x() / kSpacing)), y);
    if (!fresh) at->second = std::max(at->second, y);
  }
  double level = 0.0;
  for (const auto& [column, y] : column_top) level += y / static_cast<double>(column_top.size());
  return level;
}

class Volume : public ::testing::TestWithParam<int> {};

// Seed 0: the lattice itself; others: each fluid particle moved by a uniform random offset of at most 1e-6 l0.
Particles start(const Scene& scene, int seed) {
  Particles p = build_particles(scene);
  if (seed == 0) return p;
  std::mt19937 random(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> offset(-1e-6 * kSpacing, 1e-6 * kSpacing);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::Fluid) p.position[i] += Vec2(offset(random), offset(random));
  return p;
}

TEST_P(Volume, Issue29HydrostaticLevelWithin1mmAfter5s) {
  auto file = cases::CaseFile::parse(kCase, "volume.toml");
  const Scene scene = read_scene(file);
  Simulation sim(scene.fluid, start(scene, GetParam()));
  const std::size_t fluid_start = sim.particles().count(Kind::Fluid);
  double sum = 0.0;
  int samples = 0;
  while (sim.time() < kEnd - 1e-12) {
    sim.step(scene.fluid.time.dt);
    if (sim.time() <= kEnd - kWindow) continue;
    sum += water_level(sim.particles());
    ++samples;
  }
  ASSERT_GT(samples, 2000);
  EXPECT_EQ(sim.particles().count(Kind::Fluid), fluid_start);
  const double level = sum / samples;
  std::printf("volume, start %d: water level over %.1f-%.1f s %.5f m (initial %.5f m, tolerance 1 mm)\n", GetParam(),
              kEnd - kWindow, kEnd, level, kDepth);
  EXPECT_LT(std::abs(level - kDepth), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Starts, Volume, ::testing::Values(0, 1, 2));

}  // namespace
}  // namespace mpsfem::fluid
