#include "mpsfem/fluid/collision.hpp"

namespace mpsfem::fluid {

void apply_collisions(const Particles& particles, const NeighbourList& neighbours, const CollisionModel& model,
                      std::vector<Vec2>& velocity_star) {
  if (model.distance <= 0.0) return;
  const int n = static_cast<int>(particles.size());
  // Each particle takes its own share of every pair impulse from the velocities before
  // the collisions, so the loop writes only its own entry of a separate buffer.
  std::vector<Vec2> corrected(velocity_star);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (particles.kind[i] != Kind::Fluid) continue;
    neighbours.for_each(i, model.distance, [&](int j, double r) {
      if (r <= 0.0) return;
      const Vec2 normal = (particles.position[j] - particles.position[i]) / r;
      const double approach = (velocity_star[i] - velocity_star[j]).dot(normal);
      if (approach <= 0.0) return;
      // Equal masses share the impulse; a wall particle takes none of it.
      const double share = particles.kind[j] == Kind::Fluid ? 0.5 : 1.0;
      corrected[i] -= share * (1.0 + model.restitution) * approach * normal;
    });
  }
  velocity_star.swap(corrected);
}

}  // namespace mpsfem::fluid
