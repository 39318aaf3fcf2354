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

void predicted_number_density(const Particles& particles, const NeighbourList& neighbours,
                              const std::vector<Vec2>& velocity_star, double dt, double re, double search_radius,
                              std::vector<double>& out) {
  const int n = static_cast<int>(particles.size());
  out.resize(particles.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    const Vec2 xi = particles.position[i] + dt * velocity_star[i];
    double sum = 0.0;
    neighbours.for_each(i, search_radius, [&](int j, double) {
      sum += kernel_weight((particles.position[j] + dt * velocity_star[j] - xi).norm(), re);
    });
    out[i] = sum;
  }
}

}  // namespace mpsfem::fluid
