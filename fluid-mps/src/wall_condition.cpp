#include "mpsfem/fluid/wall_condition.hpp"

#include "mpsfem/fluid/kernel.hpp"

namespace mpsfem::fluid {

void mark_wall_condition(Particles& particles, const NeighbourList& neighbours, const WallConditionModel& model,
                         std::vector<Vec2>& facing) {
  const int n = static_cast<int>(particles.size());
  facing.assign(particles.size(), Vec2::Zero());
#pragma omp parallel for schedule(static)
  for (int s = 0; s < n; ++s) {
    if (particles.kind[s] == Kind::Fluid) continue;
    const Vec2& rs = particles.position[s];
    Vec2 away = Vec2::Zero();
    neighbours.for_each(s, model.re_facing, [&](int k, double r) {
      if (r > 0.0 && particles.kind[k] != Kind::Fluid && particles.body[k] == particles.body[s]) away += (rs - particles.position[k]) * (kernel_weight(r, model.re_facing) / r);
    });
    const double size = away.norm();
    if (size >= model.facing_floor) facing[s] = away / size;
  }
#pragma omp parallel for schedule(static)
  for (int s = 0; s < n; ++s) {
    if (particles.kind[s] == Kind::Fluid) continue;
    bool wet = false;
    neighbours.for_each(s, model.re_wet, [&](int f, double) {
      wet = wet || (particles.kind[f] == Kind::Fluid && sees(facing, particles, f, s));
    });
    particles.free_surface[s] = wet ? 0 : kDryWall;
    if (!wet) particles.pressure[s] = 0.0;
  }
}

}  // namespace mpsfem::fluid
