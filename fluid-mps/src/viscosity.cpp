#include "mpsfem/fluid/viscosity.hpp"

#include "mpsfem/fluid/kernel.hpp"

namespace mpsfem::fluid {

void intermediate_velocity(const Particles& particles, const NeighbourList& neighbours, const ViscosityModel& model,
                           double dt, std::vector<Vec2>& velocity_star) {
  const int n = static_cast<int>(particles.size());
  velocity_star.resize(particles.size());
  const double laplacian_scale = 2.0 * kDimensions / (model.n0 * model.lambda);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    const Vec2& vi = particles.velocity[i];
    if (particles.kind[i] != Kind::Fluid) {
      // A solid particle is a ghost of the fluid (wall_condition.hpp): its pressure gradient is rho g, which takes
      // this back to its own velocity, so the divergence of V* sees only the fluid's motion relative to it.
      velocity_star[i] = vi + dt * model.gravity;
      continue;
    }
    Vec2 sum = Vec2::Zero();
    neighbours.for_each(i, model.re,
                        [&](int j, double r) { sum += (particles.velocity[j] - vi) * kernel_weight(r, model.re); });
    velocity_star[i] = vi + dt * (model.kinematic_viscosity * laplacian_scale * sum + model.gravity);
  }
}

}  // namespace mpsfem::fluid
