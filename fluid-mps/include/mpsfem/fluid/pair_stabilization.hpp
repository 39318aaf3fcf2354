// Dynamic stabilisation of close pairs (after Tsuruta et al. 2013): a fluid particle whose distance to a
// neighbour would fall below `distance` at the end of the step (predicted with this step's corrected
// velocities) gets a velocity change along the pair that removes `strength` of that shortfall within the
// step, shared equally between two fluid particles and taken whole against a wall or dummy particle.
// It is a repulsion that depends on the arrangement alone, not on the pressure: what keeps an offset-free
// pressure gradient (GradientForm::Difference) from letting particles clump.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

#include <vector>

namespace mpsfem::fluid {

struct PairStabilization {
  double distance = 0.0;  // m; 0: off
  double strength = 1.0;  // 0..1
  double search = 0.0;    // neighbour radius to look for pairs in (at least distance plus the step's approach)
  // s, T: a step of dt >= T removes the shortfall within the step, as above; a shorter one changes the velocity
  // by dt / T of what removing it within T would, (distance - gap) dt / T^2: an acceleration, so that a step cut
  // into pieces (Simulation::advance after a broken Courant limit) pushes as hard in total as the whole step.
  // Removing the shortfall within each piece pushed a squeezed surface particle at a plate to 54 m/s in 1/16
  // pieces. Simulation sets T to the nominal [time] dt; 0 removes it within every step.
  double time_scale = 0.0;
};

// Changes the velocities of fluid particles in place; positions are those at the start of the step.
void stabilize_pairs(Particles& particles, const NeighbourList& neighbours, const PairStabilization& model, double dt);

}  // namespace mpsfem::fluid
