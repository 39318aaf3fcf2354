// Pressure of dummy particles, which are never unknowns: a kernel-weighted average of
// the fluid and wall particles around them, each corrected by the hydrostatic difference
// rho g . (r_dummy - r_j) so that the deeper dummy layers do not under-predict.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

namespace mpsfem::fluid {

struct DummyPressureModel {
  double re;
  double density;
  Vec2 gravity;
};

void interpolate_dummy_pressure(Particles& particles, const NeighbourList& neighbours, const DummyPressureModel& model);

}  // namespace mpsfem::fluid
