// Pressure-gradient correction (paper eq. 3: p_j + p_i as written, or Koshizuka's p_j - p_min)
// and the position update of the fluid particles.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

namespace mpsfem::fluid {

// Sum: (p_j + p_i) as the paper writes eq. 3. Minimum: (p_j - p_min,i) of Koshizuka et al.,
// p_min,i the smallest pressure among i and its gradient neighbours.
enum class GradientForm { Sum, Minimum };

// Where the gradient is divided by the particle's own moment matrix C_i = sum_j w_ij r_ij r_ij^T / r_ij^2
// instead of n0/d (exact for a linear pressure on a truncated neighbourhood; see CASE.md):
// nowhere (the paper), only at free-surface particles, or at every fluid particle.
enum class GradientCorrection { None, Surface, All };

struct PressureGradientModel {
  double re;
  double n0;
  double density;
  GradientForm form = GradientForm::Sum;
  GradientCorrection correction = GradientCorrection::None;
};

// For fluid particles: v = v* - dt/rho <grad p>, r += dt v. Negative pressures count as
// 0 here: with the p_j + p_i form they would pull particles together and let them clump.
void correct_velocity_and_move(Particles& particles, const NeighbourList& neighbours, const PressureGradientModel& model,
                               const std::vector<Vec2>& velocity_star, double dt);

}  // namespace mpsfem::fluid
