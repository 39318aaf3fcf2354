// Particle number density, paper eq. 7.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

namespace mpsfem::fluid {

// n_i = sum_j W(|r_j - r_i|, re) over all neighbours (fluid, wall and dummy), into particles.number_density.
void compute_number_density(Particles& particles, const NeighbourList& neighbours, double re);

// n*_i at the predicted positions x* = x + dt V* (every kind moves with its V*), over the pairs
// of the current neighbour list (which reaches search_radius, so pairs within re at x* are in it).
void predicted_number_density(const Particles& particles, const NeighbourList& neighbours,
                              const std::vector<Vec2>& velocity_star, double dt, double re, double search_radius,
                              std::vector<double>& out);

}  // namespace mpsfem::fluid
