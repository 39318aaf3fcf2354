#include "mpsfem/fluid/particle_shifting.hpp"

#include "mpsfem/fluid/kernel.hpp"

namespace mpsfem::fluid {

namespace {

// sum_j w(r_ij) r_ij / r_ij^2 over the neighbours within re: (n0/d) grad C at the lattice scale.
Vec2 concentration_gradient(const Particles& particles, const NeighbourList& neighbours, int i, double re) {
  Vec2 sum = Vec2::Zero();
  neighbours.for_each(i, re, [&](int j, double r) {
    if (r > 0.0) sum += kernel_weight(r, re) / (r * r) * (particles.position[j] - particles.position[i]);
  });
  return sum;
}

}  // namespace

void particle_shifts(const Particles& particles, const NeighbourList& neighbours, const ShiftingModel& model,
                     std::vector<Vec2>& shifts) {
  if (model.coefficient <= 0.0) {  // off: no shifts at all, so the caller's loop over them does nothing
    shifts.clear();
    return;
  }
  shifts.assign(particles.size(), Vec2::Zero());
  const int n = static_cast<int>(particles.size());
  const double scale = model.step_fraction * model.coefficient * model.spacing * model.spacing * kDimensions / model.n0;
  const double cap = model.step_fraction * model.max_fraction * model.spacing;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (particles.kind[i] != Kind::Fluid) continue;
    bool near_surface = particles.free_surface[i] == kOnSurface;
    neighbours.for_each(i, model.re, [&](int j, double) { near_surface = near_surface || particles.free_surface[j] == kOnSurface; });
    Vec2 shift = -scale * concentration_gradient(particles, neighbours, i, model.re);
    if (near_surface) {
      // The centroid of the wider neighbourhood: unweighted, so the particle's own offset tilts it little.
      Vec2 inward = Vec2::Zero();
      neighbours.for_each(i, model.normal_radius, [&](int j, double) { inward += particles.position[j] - particles.position[i]; });
      const double length = inward.norm();
      if (length > 0.0) {
        const Vec2 normal = inward / length;
        shift -= shift.dot(normal) * normal;
      }
    }
    const double size = shift.norm();
    shifts[i] = size > cap ? Vec2(shift * (cap / size)) : shift;
  }
}

}  // namespace mpsfem::fluid
