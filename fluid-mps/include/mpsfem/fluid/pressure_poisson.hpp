// Assembly of the pressure Poisson equation, paper eq. 8, with the mixed source of
// Tanaka & Masunaga / Lee et al., at every fluid particle that is not on the free surface:
//   <lap p>_i = (1 - gamma) rho/dt div V*_i - gamma rho/dt^2 (n_i - n0)/n0,
// with n_i the number density over the Laplacian radius (4 l0), and over the number-density radius (2.1 l0) within
// surface_band of a free-surface particle, where the wider sum would count the missing water above the surface.
// Over 2.1 l0 a disordered arrangement of the same density sums to 1-2% more than the square lattice's n0, so
// that the source held still water 2% expanded; over 4 l0 the sum follows the density (fluid-mps/METHOD.md).
// and, at every wet solid particle, the wall condition of wall_condition.hpp:
//   sum_f L_sf (p_s - p_f) = rho sum_f L_sf g . (r_s - r_f).
// The fluid rows' Laplacian reaches the solid particles they see with the same weights L, so the matrix is
// symmetric; it is negated to be positive definite. Surface neighbours (their pressure fixed beforehand, see
// assign_surface_pressure) only add to the diagonal and the right-hand side, and a small compressibility term
// kappa rho/dt^2 (p^{k+1} - p^k) (diagonal shift plus p^k on the right-hand side) keeps a blob without any
// surface particle solvable.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

#include <Eigen/SparseCore>

namespace mpsfem::fluid {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

struct PoissonModel {
  double re_laplacian;
  double n0_laplacian;
  double lambda;
  double re_divergence;
  double n0_divergence;
  double n0_number_density;
  double surface_band;     // m: within it of a free-surface particle the source's n is over the shorter radius
  double density;          // rho, kg/m^3
  double gamma;            // weight of the number-density source
  double compressibility;  // kappa, 1/Pa
  Vec2 gravity;            // m/s^2, for the wall condition
  // The step the source's error terms are measured against ([time] dt; 0: this step's dt). The velocity divergence
  // that earlier steps left (div V^n) and the number-density deviation are errors of the state, not of this step:
  // divided by a step cut shorter than the one before, they asked the pressure to remove them in that shorter
  // time, and a step half as long as the last gave -19 kPa for +8.9 kPa deep in still water (a quarter: -160 kPa;
  // CASE.md, "The pressure after a change of step"). With the nominal step the source is
  //   (1 - gamma) rho (div V^n / nominal + div a) - gamma rho/nominal^2 (n_i - n0)/n0,   a = (V* - V^n)/dt,
  // the same as eq. 8 when dt is the nominal step, and this step's accelerations are projected in full.
  double nominal_dt = 0.0;
};

struct PoissonSystem {
  SparseMatrix matrix;               // symmetric positive definite, both triangles stored
  Eigen::VectorXd rhs;
  std::vector<int> particle_of_unknown;
  std::vector<int> unknown_of_particle;  // -1 for Dirichlet (surface) and dry solid particles
};

// Needs free_surface (mark_wall_condition and detect_free_surface of this step), the surface particles' pressure,
// the solids' facing directions, velocity_star from the explicit stage and the number density of this step.
void assemble_pressure_poisson(const Particles& particles, const NeighbourList& neighbours,
                               const std::vector<Vec2>& facing, const std::vector<Vec2>& velocity_star,
                               const PoissonModel& model, double dt, PoissonSystem& system);

}  // namespace mpsfem::fluid
