// Particle number density, paper eq. 7.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

namespace mpsfem::fluid {

// n_i = sum_j W(|r_j - r_i|, re) over all neighbours (fluid, wall and dummy), into particles.number_density.
void compute_number_density(Particles& particles, const NeighbourList& neighbours, double re);

}  // namespace mpsfem::fluid
