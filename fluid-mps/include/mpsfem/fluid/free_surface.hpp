// Free-surface detection: the neighbour-asymmetry vector F of paper eq. 9 combined with
// the number density. Surface particles get the Dirichlet condition p = 0.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

namespace mpsfem::fluid {

struct FreeSurfaceThresholds {
  double asymmetry = 0.9;      // alpha: |F| > alpha |F|0 marks a surface particle ...
  double density = 0.97;       // ... when also n < beta n0 (beta = density)
  double density_alone = 0.8;  // n below this fraction of n0 is a surface particle whatever F says
  // false: n < beta n0 AND |F| > alpha |F|0; true: n < beta n0 OR |F| > alpha |F|0 (see CASE.md).
  bool either = false;
};

struct FreeSurfaceModel {
  double re;                  // number-density radius
  double n0;                  // lattice number density for re
  double asymmetry0;          // |F|0
  FreeSurfaceThresholds thresholds;
};

// Sets particles.free_surface for fluid and wall particles (never for dummies, which are
// not unknowns). Needs particles.number_density of this step.
void detect_free_surface(Particles& particles, const NeighbourList& neighbours, const FreeSurfaceModel& model);

}  // namespace mpsfem::fluid
