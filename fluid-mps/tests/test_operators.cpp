// The particle interaction models on the ideal square lattice against exact values.
#include "lattice.hpp"
#include "mpsfem/fluid/free_surface.hpp"
#include "mpsfem/fluid/kernel.hpp"
#include "mpsfem/fluid/number_density.hpp"
#include "mpsfem/fluid/pressure_gradient.hpp"
#include "mpsfem/fluid/viscosity.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mpsfem::fluid {
namespace {

constexpr double kSpacing = 0.01;

TEST(Kernel, WeightOfEquation2) {
  EXPECT_DOUBLE_EQ(kernel_weight(0.0, 2.1), 1.0 / 0.15 - 1.0);
  EXPECT_NEAR(kernel_weight(1.0, 2.1), 2.1 / 1.165 - 1.0, 1e-15);
  EXPECT_EQ(kernel_weight(2.1, 2.1), 0.0);  // zero from re on
  EXPECT_NEAR(kernel_weight(2.1 - 1e-12, 2.1), 0.0, 1e-11);  // and continuous there
}

// Sums over the lattice neighbours written out by hand (distances 1, sqrt 2 and 2 within 2.1;
// for 4.0 the reference is an independent enumeration in Python over a 11 x 11 block).
TEST(Kernel, LatticeNumberDensityAndLambda) {
  const LatticeConstants c = lattice_constants(kSpacing, Radii::in_spacings(kSpacing));
  const double by_hand_2_1 = 4.0 * (2.1 / 1.165 - 1.0) + 4.0 * (2.1 / (0.85 * std::sqrt(2.0) + 0.315) - 1.0) +
                             4.0 * (2.1 / 2.015 - 1.0);
  EXPECT_NEAR(c.n0_number_density, by_hand_2_1, 1e-12);
  EXPECT_NEAR(c.n0_number_density, 4.9159819104080285, 1e-12);
  EXPECT_NEAR(c.n0_laplacian, 24.536028293238154, 1e-10);
  EXPECT_NEAR(c.lambda / (kSpacing * kSpacing), 4.06598630872686, 1e-10);
}

TEST(NumberDensity, CentreOfLatticeHasN0) {
  testing::Lattice lattice(kSpacing, 6, 2.1 * kSpacing, 4.0 * kSpacing);
  compute_number_density(lattice.particles, lattice.neighbours, 2.1 * kSpacing);
  EXPECT_NEAR(lattice.particles.number_density[lattice.centre_index()], lattice_number_density(kSpacing, 2.1 * kSpacing),
              1e-12);
}

// <lap phi> of eq. 5 is exact for quadratic fields on the lattice (by symmetry sum W r^2 = n0 lambda).
TEST(Laplacian, QuadraticFieldIsExact) {
  testing::Lattice lattice(kSpacing, 6, 2.1 * kSpacing, 4.0 * kSpacing);
  const LatticeConstants c = lattice_constants(kSpacing, Radii::in_spacings(kSpacing));
  Particles& p = lattice.particles;
  // vx = 3 x^2 + 2 y^2 + x y + 5 x: lap = 10.  vy = x^2 - y^2: lap = 0.
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.position[i].x(), y = p.position[i].y();
    p.velocity[i] = {3 * x * x + 2 * y * y + x * y + 5 * x, x * x - y * y};
  }
  std::vector<Vec2> velocity_star;
  const double dt = 1.0, nu = 1.0;
  intermediate_velocity(p, lattice.neighbours, {4.0 * kSpacing, c.n0_laplacian, c.lambda, nu, Vec2::Zero()}, dt,
                        velocity_star);
  const int i = lattice.centre_index();
  const Vec2 laplacian = (velocity_star[i] - p.velocity[i]) / (nu * dt);
  EXPECT_NEAR(laplacian.x(), 10.0, 1e-9);
  EXPECT_NEAR(laplacian.y(), 0.0, 1e-9);
}

// <grad p> is exact for linear fields on the full lattice.
TEST(Gradient, LinearFieldIsExact) {
  testing::Lattice lattice(kSpacing, 6, 2.1 * kSpacing, 4.0 * kSpacing);
  const LatticeConstants c = lattice_constants(kSpacing, Radii::in_spacings(kSpacing));
  Particles& p = lattice.particles;
  const Vec2 slope{1200.0, -3400.0};  // Pa/m
  for (std::size_t i = 0; i < p.size(); ++i) p.pressure[i] = 1000.0 + slope.dot(p.position[i]);
  const std::vector<Vec2> velocity_star(p.size(), Vec2::Zero());
  const int i = lattice.centre_index();
  const Vec2 before = p.position[i];
  const double dt = 1e-3, rho = 1000.0;
  const std::vector<Vec2> facing(p.size(), Vec2::Zero());
  correct_velocity(p, lattice.neighbours, facing, {2.1 * kSpacing, c.n0_gradient, rho}, velocity_star, dt);
  move_fluid(p, dt);
  const Vec2 gradient = -p.velocity[i] * rho / dt;
  EXPECT_NEAR(gradient.x(), slope.x(), 1e-9 * slope.norm());
  EXPECT_NEAR(gradient.y(), slope.y(), 1e-9 * slope.norm());
  EXPECT_NEAR((p.position[i] - before - dt * p.velocity[i]).norm(), 0.0, 1e-15);
}

// The top row of a lattice block is the surface; the interior is not, whatever the thresholds' defaults.
TEST(FreeSurface, TopRowOfBlockDetectedInteriorNot) {
  testing::Lattice lattice(kSpacing, 6, 2.1 * kSpacing, 4.0 * kSpacing);
  const LatticeConstants c = lattice_constants(kSpacing, Radii::in_spacings(kSpacing));
  compute_number_density(lattice.particles, lattice.neighbours, 2.1 * kSpacing);
  detect_free_surface(lattice.particles, lattice.neighbours,
                      {2.1 * kSpacing, c.n0_number_density, c.surface_asymmetry, FreeSurfaceThresholds{}});
  const int side = 2 * lattice.half_width + 1;
  int interior_marked = 0, edge_missed = 0;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const bool edge = i == 0 || j == 0 || i == side - 1 || j == side - 1;
      const bool marked = lattice.particles.free_surface[j * side + i];
      const bool deep = i >= 2 && j >= 2 && i < side - 2 && j < side - 2;
      interior_marked += deep && marked;
      edge_missed += edge && !marked;
    }
  EXPECT_EQ(interior_marked, 0);
  EXPECT_EQ(edge_missed, 0);
}

// A sparse patch deep inside (the centre's four nearest neighbours pushed out by 0.1 l0: n = 0.88 n0, F = 0) is
// marked by the number density alone, but not once the void check asks for asymmetry over the Laplacian radius;
// the block's edges stay marked either way.
TEST(FreeSurface, VoidCheckKeepsASparsePatchInsideTheWater) {
  testing::Lattice lattice(kSpacing, 8, 2.1 * kSpacing, 4.0 * kSpacing);
  const int side = 2 * lattice.half_width + 1, centre = lattice.centre_index();
  for (int k : {centre - 1, centre + 1, centre - side, centre + side})
    lattice.particles.position[k] += 0.1 * (lattice.particles.position[k] - lattice.particles.position[centre]);
  CellList cells;
  NeighbourList neighbours;
  cells.build(lattice.particles.position, search_cell_size(4.0 * kSpacing));
  neighbours.build(lattice.particles.position, cells, 2.1 * kSpacing, 4.0 * kSpacing);
  const LatticeConstants c = lattice_constants(kSpacing, Radii::in_spacings(kSpacing));
  compute_number_density(lattice.particles, neighbours, 2.1 * kSpacing);
  const double ratio = lattice.particles.number_density[centre] / c.n0_number_density;
  ASSERT_GT(ratio, 0.8);
  ASSERT_LT(ratio, 0.97);
  for (double void_asymmetry : {0.0, 0.2}) {
    FreeSurfaceThresholds thresholds;
    thresholds.void_asymmetry = void_asymmetry;
    detect_free_surface(lattice.particles, neighbours,
                        {2.1 * kSpacing, c.n0_number_density, c.surface_asymmetry, thresholds, 4.0 * kSpacing,
                         c.n0_laplacian, c.surface_asymmetry_laplacian});
    EXPECT_EQ(lattice.particles.free_surface[centre], void_asymmetry == 0.0 ? 1 : 0) << void_asymmetry;
    int edge_missed = 0;
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i)
        edge_missed += (i == 0 || j == 0 || i == side - 1 || j == side - 1) && !lattice.particles.free_surface[j * side + i];
    EXPECT_EQ(edge_missed, 0) << void_asymmetry;
  }
}

}  // namespace
}  // namespace mpsfem::fluid
