#include "mpsfem/fluid/number_density.hpp"

#include "mpsfem/fluid/kernel.hpp"

namespace mpsfem::fluid {

void compute_number_density(Particles& particles, const NeighbourList& neighbours, double re) {
  const int n = static_cast<int>(particles.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    neighbours.for_each(i, re, [&](int, double r) { sum += kernel_weight(r, re); });
    particles.number_density[i] = sum;
  }
}

}  // namespace mpsfem::fluid
