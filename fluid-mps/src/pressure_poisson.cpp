#include "mpsfem/fluid/pressure_poisson.hpp"

#include "mpsfem/fluid/kernel.hpp"
#include "mpsfem/fluid/wall_condition.hpp"

#include <algorithm>

namespace mpsfem::fluid {

namespace {

bool is_unknown(const Particles& p, int i) { return !p.free_surface[i]; }

}  // namespace

void assemble_pressure_poisson(const Particles& particles, const NeighbourList& neighbours,
                               const std::vector<Vec2>& facing, const std::vector<Vec2>& velocity_star,
                               const PoissonModel& model, double dt, PoissonSystem& system) {
  const int n = static_cast<int>(particles.size());
  system.unknown_of_particle.assign(particles.size(), -1);
  system.particle_of_unknown.clear();
  for (int i = 0; i < n; ++i)
    if (is_unknown(particles, i)) {
      system.unknown_of_particle[i] = static_cast<int>(system.particle_of_unknown.size());
      system.particle_of_unknown.push_back(i);
    }
  const int unknowns = static_cast<int>(system.particle_of_unknown.size());
  const std::vector<int>& unknown_of = system.unknown_of_particle;

  // Row sizes first, so each thread then fills its rows of the CSR arrays in place.
  std::vector<int> row_start(unknowns + 1, 0);
#pragma omp parallel for schedule(static)
  for (int row = 0; row < unknowns; ++row) {
    const int i = system.particle_of_unknown[row];
    int count = 1;  // the diagonal
    neighbours.for_each(i, model.re_laplacian, [&](int j, double r) {
      count += r > 0.0 && unknown_of[j] >= 0 && in_pressure_stencil(particles, facing, i, j);
    });
    row_start[row + 1] = count;
  }
  for (int row = 0; row < unknowns; ++row) row_start[row + 1] += row_start[row];

  SparseMatrix& a = system.matrix;
  a.resize(unknowns, unknowns);
  a.resizeNonZeros(row_start[unknowns]);
  std::copy(row_start.begin(), row_start.end(), a.outerIndexPtr());
  system.rhs.resize(unknowns);

  const double laplacian_scale = 2.0 * kDimensions / (model.n0_laplacian * model.lambda);
  const double divergence_scale = kDimensions / model.n0_divergence;
  const double diagonal_shift = model.compressibility * model.density / (dt * dt);
  const double velocity_source = (1.0 - model.gamma) * model.density / dt;
  const double nominal = model.nominal_dt > 0.0 ? model.nominal_dt : dt;
  const double density_source = model.gamma * model.density / (nominal * nominal);
  // div(V* + carried V^n) / dt = div V^n / nominal + div a (PoissonModel::nominal_dt); zero at the nominal step.
  const double carried = dt / nominal - 1.0;

#pragma omp parallel for schedule(static)
  for (int row = 0; row < unknowns; ++row) {
    const int i = system.particle_of_unknown[row];
    const bool solid = particles.kind[i] != Kind::Fluid;
    const Vec2& ri = particles.position[i];
    // Neighbours come in increasing index, and unknowns are numbered in particle order, so the columns come
    // sorted as Eigen needs them: the diagonal goes in where the first neighbour beyond i would.
    int* column = a.innerIndexPtr();
    double* value = a.valuePtr();
    int k = row_start[row], diagonal_slot = -1;
    double diagonal = diagonal_shift, known = 0.0, wide_density = 0.0;
    bool near_surface = false;
    neighbours.for_each_in_index_order(i, model.re_laplacian, [&](int j, double r) {
      if (r > 0.0) wide_density += kernel_weight(r, model.re_laplacian);
      if (r < model.surface_band && particles.free_surface[j] == kOnSurface) near_surface = true;
      if (r <= 0.0 || !in_pressure_stencil(particles, facing, i, j)) return;
      const double w = laplacian_scale * kernel_weight(r, model.re_laplacian);
      diagonal += w;
      // The wall condition's hydrostatic step from the fluid particle j to the solid particle i.
      if (solid) known += w * model.density * model.gravity.dot(ri - particles.position[j]);
      if (unknown_of[j] < 0) {
        known += w * particles.pressure[j];  // the surface value assign_surface_pressure set
        return;
      }
      if (diagonal_slot < 0 && j > i) diagonal_slot = k++;
      column[k] = unknown_of[j];
      value[k++] = -w;
    });
    if (diagonal_slot < 0) diagonal_slot = k;
    column[diagonal_slot] = row;
    value[diagonal_slot] = diagonal;

    // The compressibility term is kappa rho/dt^2 (p^{k+1} - p^k): with p^k on the right-hand side it keeps the
    // matrix SPD without biasing a steady pressure (a bare diagonal shift screens the pressure over a length
    // dt / sqrt(kappa rho), 0.4 m for kappa = 1e-9 and dt = 4e-4 s: half the hydrostatic pressure was missing).
    const double previous = diagonal_shift * std::max(particles.pressure[i], 0.0);
    if (solid) {
      system.rhs[row] = known + previous;
      continue;
    }
    double divergence = 0.0;
    neighbours.for_each(i, model.re_divergence, [&](int j, double r) {
      if (r <= 0.0 || !in_pressure_stencil(particles, facing, i, j)) return;
      Vec2 dv = velocity_star[j] - velocity_star[i];
      if (carried != 0.0) dv += carried * (particles.velocity[j] - particles.velocity[i]);
      divergence += dv.dot(particles.position[j] - ri) / (r * r) * kernel_weight(r, model.re_divergence);
    });
    divergence *= divergence_scale;
    const double compression = near_surface
        ? (particles.number_density[i] - model.n0_number_density) / model.n0_number_density
        : (wide_density - model.n0_laplacian) / model.n0_laplacian;
    // Negated eq. 8 (the matrix holds -<lap>).
    system.rhs[row] = -velocity_source * divergence + density_source * compression + previous + known;
  }
}

}  // namespace mpsfem::fluid
