// Explicit part of the fractional step: viscous diffusion by the Laplacian model
// (paper eq. 5) plus gravity, giving the intermediate velocity V*.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

namespace mpsfem::fluid {

struct ViscosityModel {
  double re;                   // Laplacian radius
  double n0;                   // lattice number density for re
  double lambda;
  double kinematic_viscosity;  // m^2/s
  Vec2 gravity;                // m/s^2
};

// velocity_star = v + dt (nu <lap v> + g) for fluid particles, v + dt g for solid ones (their prescribed velocity
// v, as ghosts of the fluid). Every neighbour kind contributes its velocity (no-slip walls).
void intermediate_velocity(const Particles& particles, const NeighbourList& neighbours, const ViscosityModel& model,
                           double dt, std::vector<Vec2>& velocity_star);

}  // namespace mpsfem::fluid
