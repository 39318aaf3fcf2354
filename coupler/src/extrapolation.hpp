// Substep kinematics inside one structure window (paper eq. 21): the velocity grows
// with the window's starting acceleration, dy_{n+i} = dy_{n+i-1} + ddy_n dt_f, and the
// displacement is its exact integral, y_{n+i} = y_n + t dy_n + t^2/2 ddy_n, t = i dt_f.
#pragma once

#include "interface_state.hpp"

namespace mpsfem::coupler {

struct NodalKinematics {
  NodalField displacement, velocity;
};

NodalKinematics extrapolate(const NodalState& start, double elapsed);

}  // namespace mpsfem::coupler
