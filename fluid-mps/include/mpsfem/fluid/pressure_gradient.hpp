// Pressure-gradient correction and the position update of the fluid particles.
//
// The gradient is offset-free, (p_j - p_i), divided by the particle's own moment matrix
// C_i = sum_j w_ij r_ij r_ij^T / r_ij^2 instead of n0/d: exact for a linear pressure on any arrangement, so a
// hydrostatic field pushes no particle sideways (METHOD.md). It has no repulsion against clumping; the pair
// stabilisation and particle shifting give that. Its neighbours are the fluid and the wet solid particles each
// particle sees (wall_condition.hpp).
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

#include <vector>

namespace mpsfem::fluid {

struct PressureGradientModel {
  double re;
  double n0;
  double density;
};

// For fluid particles: v = v* - dt/rho <grad p>.
void correct_velocity(Particles& particles, const NeighbourList& neighbours, const std::vector<Vec2>& facing,
                      const PressureGradientModel& model, const std::vector<Vec2>& velocity_star, double dt);

// r += dt v for the fluid particles (all gradients of the step must be taken before).
void move_fluid(Particles& particles, double dt);

}  // namespace mpsfem::fluid
