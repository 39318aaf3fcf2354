// Fickian particle shifting (Lind et al. 2012): each fluid particle moves a little down the gradient of
// the particle concentration, dr = -A l0^2 grad C with C = n / n0, so that clumps and voids even out.
// It is what keeps an offset-free pressure gradient (GradientForm::Difference, which pushes no particle
// apart) from clumping. At and next to the free surface only the part along the surface is kept (a
// shift across it would move the surface); the normal there points to the centroid of the neighbours
// within the wider normal radius. Wall and dummy particles count in C (fluid is not shifted into a wall) and never move.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

#include <vector>

namespace mpsfem::fluid {

struct ShiftingModel {
  double coefficient;    // A; 0: no shifting
  double re;             // radius of C (the number-density radius)
  double n0;             // lattice number density at re
  double spacing;        // l0
  double normal_radius;  // radius of the surface normal
  double max_fraction = 0.1;  // a shift is at most this many spacings
  // The step's share of the nominal [time] dt (at most 1): A acts per nominal step, so the pieces of a step that
  // Simulation::advance cut up shift as much together as the whole step would.
  double step_fraction = 1.0;
};

// The shift of every particle (zero for non-fluid particles); empty when the coefficient is 0.
void particle_shifts(const Particles& particles, const NeighbourList& neighbours, const ShiftingModel& model,
                     std::vector<Vec2>& shifts);

}  // namespace mpsfem::fluid
