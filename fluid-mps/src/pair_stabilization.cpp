#include "mpsfem/fluid/pair_stabilization.hpp"

#include <algorithm>

namespace mpsfem::fluid {

void stabilize_pairs(Particles& particles, const NeighbourList& neighbours, const PairStabilization& model, double dt) {
  if (model.distance <= 0.0) return;
  const int n = static_cast<int>(particles.size());
  const double longer = std::max(dt, model.time_scale);
  const double rate = dt / (longer * longer);  // 1/dt for a step of at least T
  // Every particle's change comes from the velocities before any change, so the loop writes only its own entry.
  std::vector<Vec2> change(particles.size(), Vec2::Zero());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (particles.kind[i] != Kind::Fluid) continue;
    neighbours.for_each(i, model.search, [&](int j, double r) {
      if (r <= 0.0) return;
      const Vec2 ahead = particles.position[j] - particles.position[i] + dt * (particles.velocity[j] - particles.velocity[i]);
      const double gap = ahead.norm();
      if (gap >= model.distance || gap <= 0.0) return;
      const double share = particles.kind[j] == Kind::Fluid ? 0.5 : 1.0;
      change[i] -= share * model.strength * (model.distance - gap) * rate * (ahead / gap);
    });
  }
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) particles.velocity[i] += change[i];
}

}  // namespace mpsfem::fluid
