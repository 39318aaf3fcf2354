// What keeps an offset-free pressure gradient from letting particles clump: the difference form's exactness on
// a disordered neighbourhood, the pair stabilisation's end-of-step distance, and particle shifting's direction.
#include "lattice.hpp"
#include "mpsfem/fluid/free_surface.hpp"
#include "mpsfem/fluid/kernel.hpp"
#include "mpsfem/fluid/pair_stabilization.hpp"
#include "mpsfem/fluid/particle_shifting.hpp"
#include "mpsfem/fluid/pressure_gradient.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mpsfem::fluid {
namespace {

constexpr double kSpacing = 0.01;

// Lattice positions moved by up to 0.2 l0 in each direction (a settled fluid is never the ideal lattice).
testing::Lattice disordered_lattice(unsigned seed) {
  testing::Lattice lattice(kSpacing, 6, 2.1 * kSpacing, 4.0 * kSpacing);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-0.2 * kSpacing, 0.2 * kSpacing);
  for (Vec2& r : lattice.particles.position) r += Vec2(offset(random), offset(random));
  lattice.cells.build(lattice.particles.position, 4.0 * kSpacing);
  lattice.neighbours.build(lattice.particles.position, lattice.cells, 2.1 * kSpacing, 4.0 * kSpacing);
  return lattice;
}

Vec2 gradient_at_centre(testing::Lattice& lattice, const PressureGradientModel& model) {
  Particles& p = lattice.particles;
  const std::vector<Vec2> velocity_star(p.size(), Vec2::Zero());
  const double dt = 1e-3;
  const std::vector<Vec2> facing(p.size(), Vec2::Zero());
  correct_velocity(p, lattice.neighbours, facing, model, velocity_star, dt);
  return -p.velocity[lattice.centre_index()] * model.density / dt;
}

// A hydrostatic-like linear pressure on a disordered arrangement: the corrected difference form gives the exact
// gradient (so it pushes no particle sideways), and a constant added to every pressure changes nothing.
TEST(DifferenceGradient, ExactForLinearPressureOnDisorderedParticles) {
  testing::Lattice lattice = disordered_lattice(7);
  const LatticeConstants c = lattice_constants(kSpacing, Radii::in_spacings(kSpacing));
  Particles& p = lattice.particles;
  const Vec2 slope{300.0, -9810.0};  // Pa/m
  const PressureGradientModel difference{2.1 * kSpacing, c.n0_gradient, 1000.0};
  for (std::size_t i = 0; i < p.size(); ++i) p.pressure[i] = 5000.0 + slope.dot(p.position[i]);
  const Vec2 exact = gradient_at_centre(lattice, difference);
  EXPECT_NEAR((exact - slope).norm(), 0.0, 1e-9 * slope.norm());
  for (std::size_t i = 0; i < p.size(); ++i) p.pressure[i] += 20000.0;
  EXPECT_NEAR((gradient_at_centre(lattice, difference) - slope).norm(), 0.0, 1e-9 * slope.norm());
}

// Two fluid particles closing in: after the stabilisation (strength 1) and the move they are exactly `distance`
// apart, each took half of the change (momentum kept); against a wall particle the fluid one takes all of it.
// A pair at rest inside the pair distance, separated by one step, and by the same interval cut into four pieces
// (as Simulation::advance does after a broken Courant limit): with the nominal step as time scale the pieces push
// apart no faster in total than the whole step; removing the shortfall within each piece instead would push
// about four times as fast.
TEST(PairStabilization, CuttingTheStepDoesNotKickHarder) {
  const double dt = 1e-3, distance = 0.9 * kSpacing;
  auto separation_speed = [&](int pieces, double time_scale) {
    Particles p;
    p.add({0.0, 0.0}, Kind::Fluid);
    p.add({0.8 * kSpacing, 0.0}, Kind::Fluid);
    for (int k = 0; k < pieces; ++k) {
      CellList cells;
      NeighbourList neighbours;
      cells.build(p.position, 2.1 * kSpacing);
      neighbours.build(p.position, cells, 2.1 * kSpacing, 2.1 * kSpacing);
      stabilize_pairs(p, neighbours, {distance, 1.0, 2.1 * kSpacing, time_scale}, dt / pieces);
      move_fluid(p, dt / pieces);
    }
    return p.velocity[1].x() - p.velocity[0].x();
  };
  const double whole = separation_speed(1, dt);
  EXPECT_NEAR(whole, 0.1 * kSpacing / dt, 1e-9);  // the shortfall removed within the step
  const double cut = separation_speed(4, dt);
  EXPECT_GT(cut, 0.5 * whole);
  EXPECT_LE(cut, whole * (1.0 + 1e-9));
  EXPECT_GT(separation_speed(4, 0.0), 3.0 * whole);  // what the time scale prevents
}

TEST(PairStabilization, PairEndsTheStepAtTheDistance) {
  const double dt = 1e-3, distance = 0.9 * kSpacing;
  for (Kind other : {Kind::Fluid, Kind::Wall}) {
    Particles p;
    p.add({0.0, 0.0}, Kind::Fluid);
    p.add({0.9 * kSpacing, 0.1 * kSpacing}, other);
    p.velocity[0] = {0.2, 0.05};
    p.velocity[1] = other == Kind::Fluid ? Vec2(-0.3, 0.0) : Vec2(0.0, 0.0);
    const Vec2 momentum = p.velocity[0] + (other == Kind::Fluid ? p.velocity[1] : Vec2::Zero());
    CellList cells;
    NeighbourList neighbours;
    cells.build(p.position, 2.1 * kSpacing);
    neighbours.build(p.position, cells, 2.1 * kSpacing, 2.1 * kSpacing);
    const Vec2 ahead = p.position[1] - p.position[0] + dt * (p.velocity[1] - p.velocity[0]);
    ASSERT_LT(ahead.norm(), distance);  // without it they would end the step closer
    stabilize_pairs(p, neighbours, {distance, 1.0, 2.1 * kSpacing}, dt);
    move_fluid(p, dt);
    if (other == Kind::Wall) p.position[1] += dt * p.velocity[1];
    EXPECT_NEAR((p.position[1] - p.position[0]).norm(), distance, 1e-12) << (other == Kind::Fluid ? "fluid" : "wall");
    if (other == Kind::Fluid) EXPECT_NEAR((p.velocity[0] + p.velocity[1] - momentum).norm(), 0.0, 1e-12);
    else EXPECT_EQ(p.velocity[1], Vec2(0.0, 0.0));
  }
}

// Shifting: nothing on the ideal lattice, a particle pushed towards a neighbour goes back away from it, and on
// the free surface the shift runs along the surface only.
TEST(ParticleShifting, AwayFromClumpsAndAlongTheSurface) {
  const LatticeConstants c = lattice_constants(kSpacing, Radii::in_spacings(kSpacing));
  const ShiftingModel model{0.05, 2.1 * kSpacing, c.n0_number_density, kSpacing, 4.0 * kSpacing};
  testing::Lattice lattice(kSpacing, 6, 2.1 * kSpacing, 4.0 * kSpacing);
  std::vector<Vec2> shifts;
  particle_shifts(lattice.particles, lattice.neighbours, model, shifts);
  EXPECT_NEAR(shifts[lattice.centre_index()].norm(), 0.0, 1e-15);

  const int centre = lattice.centre_index();
  lattice.particles.position[centre] += Vec2(0.3 * kSpacing, 0.1 * kSpacing);  // towards its right neighbour
  lattice.cells.build(lattice.particles.position, 4.0 * kSpacing);
  lattice.neighbours.build(lattice.particles.position, lattice.cells, 2.1 * kSpacing, 4.0 * kSpacing);
  particle_shifts(lattice.particles, lattice.neighbours, model, shifts);
  EXPECT_LT(shifts[centre].x(), -1e-3 * kSpacing);
  EXPECT_LE(shifts[centre].norm(), 0.1 * kSpacing + 1e-15);

  // The top row of a block, one of its particles pushed sideways towards the next: unflagged, its shift would
  // carry it up out of the water (C falls off above it); flagged as surface, the shift is along the surface.
  testing::Lattice block(kSpacing, 6, 2.1 * kSpacing, 4.0 * kSpacing);
  const int side = 2 * block.half_width + 1, top = side * (side - 1) + block.half_width;
  block.particles.position[top] += Vec2(0.3 * kSpacing, 0.0);
  block.cells.build(block.particles.position, 4.0 * kSpacing);
  block.neighbours.build(block.particles.position, block.cells, 2.1 * kSpacing, 4.0 * kSpacing);
  particle_shifts(block.particles, block.neighbours, model, shifts);
  const Vec2 unflagged = shifts[top];
  EXPECT_GT(unflagged.y(), 0.02 * kSpacing);
  for (int k = side * (side - 1); k < side * side; ++k) block.particles.free_surface[k] = kOnSurface;
  particle_shifts(block.particles, block.neighbours, model, shifts);
  EXPECT_LT(shifts[top].x(), -1e-3 * kSpacing);
  EXPECT_LT(std::abs(shifts[top].y()), 0.2 * unflagged.y());
}

}  // namespace
}  // namespace mpsfem::fluid
