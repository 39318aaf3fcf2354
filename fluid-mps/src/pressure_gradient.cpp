#include "mpsfem/fluid/pressure_gradient.hpp"

#include "mpsfem/fluid/kernel.hpp"

#include <algorithm>

namespace mpsfem::fluid {

void correct_velocity_and_move(Particles& particles, const NeighbourList& neighbours, const PressureGradientModel& model,
                               const std::vector<Vec2>& velocity_star, double dt) {
  const int n = static_cast<int>(particles.size());
  const double scale = kDimensions / model.n0;
  // Gradients use the positions of this step: compute them all before anyone moves.
  std::vector<Vec2> gradient(particles.size(), Vec2::Zero());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (particles.kind[i] != Kind::Fluid) continue;
    const Vec2& ri = particles.position[i];
    double pi = std::max(particles.pressure[i], 0.0), sign = 1.0;
    if (model.form == GradientForm::Minimum) {
      neighbours.for_each(i, model.re, [&](int j, double) { pi = std::min(pi, std::max(particles.pressure[j], 0.0)); });
      sign = -1.0;
    }
    Vec2 sum = Vec2::Zero();
    neighbours.for_each(i, model.re, [&](int j, double r) {
      if (r > 0.0)
        sum += (std::max(particles.pressure[j], 0.0) + sign * pi) / (r * r) * kernel_weight(r, model.re) *
               (particles.position[j] - ri);
    });
    gradient[i] = scale * sum;
  }
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (particles.kind[i] != Kind::Fluid) continue;
    particles.velocity[i] = velocity_star[i] - dt / model.density * gradient[i];
    particles.position[i] += dt * particles.velocity[i];
  }
}

}  // namespace mpsfem::fluid
