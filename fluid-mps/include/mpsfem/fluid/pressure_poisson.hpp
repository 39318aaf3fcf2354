// Assembly of the pressure Poisson equation, paper eq. 8, with the mixed source of
// Tanaka & Masunaga / Lee et al.:
//   <lap p>_i = (1 - gamma) rho/dt div V*_i - gamma rho/dt^2 (n_i - n0)/n0.
// Unknowns are the fluid and wall particles that are not on the free surface. The
// equation is negated so the matrix is symmetric positive definite: surface neighbours
// (their pressure fixed beforehand, see assign_surface_pressure) only add to the diagonal and the right-hand side, and a small compressibility term kappa rho/dt^2 (p^{k+1} - p^k)
// (diagonal shift plus p^k on the right-hand side) keeps a blob without any surface particle solvable.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

#include <Eigen/SparseCore>

namespace mpsfem::fluid {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

// Where the number-density source of eq. 8 acts (see CASE.md): everywhere (the paper); only where
// n > n0 (it pushes, never pulls); only at unknowns with no free-surface particle within re of the number density.
enum class DensitySourceRegion { All, Compressed, Interior };

struct PoissonModel {
  double re_laplacian;
  double n0_laplacian;
  double lambda;
  double re_divergence;
  double n0_divergence;
  double n0_number_density;
  double density;          // rho, kg/m^3
  double gamma;            // weight of the number-density source
  double compressibility;  // kappa, 1/Pa
  DensitySourceRegion density_region = DensitySourceRegion::All;
  double re_number_density = 0.0;  // for DensitySourceRegion::Interior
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
  std::vector<int> unknown_of_particle;  // -1 for Dirichlet (surface) and dummy particles
};

// Needs free_surface and the surface particles' pressure of this step; velocity_star from the explicit stage; number_density: the n of
// the source term (n^k of the paper, or n* at the predicted positions), one per particle.
void assemble_pressure_poisson(const Particles& particles, const NeighbourList& neighbours,
                               const std::vector<Vec2>& velocity_star, const std::vector<double>& number_density,
                               const PoissonModel& model, double dt, PoissonSystem& system);

}  // namespace mpsfem::fluid
