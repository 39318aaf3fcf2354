// Substep kinematics inside one structure window.
// - Staggered (paper eq. 21): the velocity grows with the window's starting acceleration,
//   dy_{n+i} = dy_{n+i-1} + ddy_n dt_f, and the displacement is its exact integral,
//   y_{n+i} = y_n + t dy_n + t^2/2 ddy_n, t = i dt_f.
// - Implicit: the window's end state is an iterate, so the substeps follow the cubic Hermite
//   curve from where the window starts (y_n, dy_n) to the iterate's (y, dy), which meets both ends
//   exactly.
#pragma once

#include "interface_state.hpp"

namespace mpsfem::coupler {

struct NodalKinematics {
  NodalField displacement, velocity;
};

NodalKinematics extrapolate(const NodalState& start, double elapsed);

// `elapsed` in [0, window]; `end` holds the window-end displacement and velocity.
NodalKinematics interpolate(const NodalKinematics& start, const NodalKinematics& end, double elapsed, double window);

}  // namespace mpsfem::coupler
