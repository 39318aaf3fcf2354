// Particle collision model (Lee et al. 2011, the reference of the paper's mixed source):
// fluid particles closer than a fraction of l0 that still approach each other lose part of
// their approach velocity. Not in the paper's section 2.1: the square start lattice is
// shear-unstable under the repulsive gradient model, and without this the rearrangement
// lets pairs clump at the surface, where the number-density source then gives pressure
// spikes that eject them.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

namespace mpsfem::fluid {

struct CollisionModel {
  double distance;     // m; 0 switches the model off
  double restitution;  // 0: fully inelastic .. 1: elastic
};

// Applied to the intermediate velocity of fluid particles (walls act as infinitely heavy).
void apply_collisions(const Particles& particles, const NeighbourList& neighbours, const CollisionModel& model,
                      std::vector<Vec2>& velocity_star);

}  // namespace mpsfem::fluid
