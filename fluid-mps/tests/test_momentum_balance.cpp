// Issue 29, criterion 2: the momentum balance between the fluid and a body. A water column collapses onto a rigid
// block held still in a closed tank (held: the limit of the criterion's spring, so the body's momentum stays zero
// and the holding force takes whatever the fluid gives it). Every step, with the pair terms of the step's pressure
// gradient recomputed from its own arrangement, neighbour list and wall condition:
//   (a) the fluid's momentum change over the step equals dt times (its weight + the pair forces that the tank's and
//       the block's particles exert on it), to round-off (1e-9 of the weight);
//   (b) the load the coupler passes on (the block's wall layer, -p l0 n, paper eq. 20) equals minus the block's
//       pair forces on the fluid, to round-off (1e-9 of the block's largest load).
// Both hold only for a gradient whose pair terms are antisymmetric; the default's offset-free, moment-corrected
// gradient (fluid-mps/METHOD.md, step 7) is not, so the test is an expected failure (CMakeLists.txt) and prints
// what it measures.
#include "mpsfem/fluid/kernel.hpp"
#include "mpsfem/fluid/particle_generation.hpp"
#include "mpsfem/fluid/scene.hpp"
#include "mpsfem/fluid/wall_condition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mpsfem::fluid {
namespace {

constexpr double kSpacing = 0.01, kRho = 1000.0;

const char* kCase = R"(
[fluid]
solver = "mps"
spacing = 0.01
reorder_every = 0
[tank]
width = 0.4
height = 0.3
[[water.blocks]]
x = [0.0, 0.1]
y = [0.0, 0.2]
[[bodies]]
name = "block"
start = [0.25, 0.0]
end = [0.25, 0.06]
thickness = 0.04
[time]
end = 0.3
dt = 1e-4
)";

struct PairForces {
  Vec2 tank = Vec2::Zero(), block = Vec2::Zero();  // on the fluid, N/m
};

// The pressure part of each fluid particle's momentum change, -l0^2 <grad p>_i, split by the solid neighbour that
// contributes it: the same gradient as correct_velocity (pressure_gradient.cpp), at the arrangement `at`.
PairForces solid_pair_forces(const Particles& p, const std::vector<Vec2>& at, const NeighbourList& neighbours,
                             const std::vector<Vec2>& facing, double re, double n0) {
  PairForces forces;
  const double scale = kDimensions / n0, full = 1.0 / scale;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::Fluid) continue;
    const int fi = static_cast<int>(i);
    Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();
    neighbours.for_each(fi, re, [&](int j, double r) {
      if (r <= 0.0 || !in_pressure_stencil(p, facing, fi, j)) return;
      const Vec2 rij = at[j] - at[i];
      moment += kernel_weight(r, re) / (r * r) * rij * rij.transpose();
    });
    const double det = moment(0, 0) * moment(1, 1) - moment(0, 1) * moment(1, 0);
    Eigen::Matrix2d inverse = scale * Eigen::Matrix2d::Identity();
    if (det > 0.01 * full * full)
      inverse << moment(1, 1) / det, -moment(0, 1) / det, -moment(1, 0) / det, moment(0, 0) / det;
    neighbours.for_each(fi, re, [&](int j, double r) {
      if (r <= 0.0 || p.kind[j] == Kind::Fluid || !in_pressure_stencil(p, facing, fi, j)) return;
      const Vec2 rij = at[j] - at[i];
      const double w = kernel_weight(r, re) / (r * r);
      const Vec2 on_fluid = -kSpacing * kSpacing * (inverse * ((p.pressure[j] - p.pressure[i]) * w * rij));
      (p.body[j] == 0 ? forces.block : forces.tank) += on_fluid;
    });
  }
  return forces;
}

TEST(MomentumBalance, Issue29FluidAndBodyMomentumBalanceToRoundOff) {
  auto file = cases::CaseFile::parse(kCase, "momentum_balance.toml");
  const Scene scene = read_scene(file);
  ASSERT_EQ(scene.bodies.size(), 1u);
  Simulation sim(scene.fluid, build_particles(scene));
  const Vec2 g = scene.fluid.gravity;
  const double mass = kRho * kSpacing * kSpacing;
  const double weight = mass * static_cast<double>(sim.particles().count(Kind::Fluid)) * g.norm();
  const Vec2 fluid_weight = weight / g.norm() * g;

  double worst_balance = 0.0, worst_load = 0.0, largest_load = 0.0, first_balance = 0.0, balance_squares = 0.0;
  Vec2 at_largest_passed = Vec2::Zero(), at_largest_reaction = Vec2::Zero();
  int steps = 0;
  while (sim.time() < scene.end_time - 1e-12) {
    const std::vector<Vec2> position = sim.particles().position, velocity = sim.particles().velocity;
    const std::vector<std::int64_t> ids = sim.particles().id;
    const double dt = scene.fluid.time.dt;
    sim.step(dt);
    const Particles& p = sim.particles();
    ASSERT_EQ(p.id, ids) << "the particles were reordered or removed: the step-by-step balance needs them in place";

    Vec2 momentum_change = Vec2::Zero(), passed = Vec2::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == Kind::Fluid) momentum_change += mass * (p.velocity[i] - velocity[i]);
      if (p.kind[i] == Kind::Wall && p.body[i] == 0)
        passed -= p.pressure[i] * kSpacing * plate_surface_normal(scene.bodies[0].plate, position[i]);
    }
    const PairForces pairs = solid_pair_forces(p, position, sim.neighbours(), sim.facing(), sim.radii().gradient,
                                               sim.lattice().n0_gradient);
    const double balance = (momentum_change / dt - fluid_weight - pairs.tank - pairs.block).norm() / weight;
    if (steps == 0) first_balance = balance;
    worst_balance = std::max(worst_balance, balance);
    balance_squares += balance * balance;
    if (passed.norm() > largest_load) {
      largest_load = passed.norm();
      at_largest_passed = passed;
      at_largest_reaction = -pairs.block;
    }
    worst_load = std::max(worst_load, (passed + pairs.block).norm());
    ++steps;
  }
  ASSERT_GT(steps, 2900);
  ASSERT_GT(largest_load, 0.0) << "the water never reached the block";
  std::printf("momentum balance over %d steps: (a) the fluid's momentum change less dt (weight + solid pair forces): "
              "%.3f of the weight at the first step, %.3f rms, %.3f at worst (tolerance 1e-9)\n", steps, first_balance,
              std::sqrt(balance_squares / steps), worst_balance);
  std::printf("momentum balance: (b) the block's load as passed on at its largest (%.2f, %.2f) N/m, minus the "
              "block's pair forces on the fluid then (%.2f, %.2f) N/m; worst difference %.3f of the largest load "
              "(tolerance 1e-9)\n", at_largest_passed.x(), at_largest_passed.y(), at_largest_reaction.x(),
              at_largest_reaction.y(), worst_load / largest_load);
  EXPECT_LT(worst_balance, 1e-9);
  EXPECT_LT(worst_load, 1e-9 * largest_load);
}

}  // namespace
}  // namespace mpsfem::fluid
