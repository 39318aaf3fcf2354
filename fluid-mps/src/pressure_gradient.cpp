#include "mpsfem/fluid/pressure_gradient.hpp"

#include "mpsfem/fluid/kernel.hpp"
#include "mpsfem/fluid/wall_condition.hpp"

namespace mpsfem::fluid {

void correct_velocity(Particles& particles, const NeighbourList& neighbours, const std::vector<Vec2>& facing,
                      const PressureGradientModel& model, const std::vector<Vec2>& velocity_star, double dt) {
  const int n = static_cast<int>(particles.size());
  const double scale = kDimensions / model.n0;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (particles.kind[i] != Kind::Fluid) continue;
    const Vec2& ri = particles.position[i];
    const double pi = particles.pressure[i];
    Vec2 sum = Vec2::Zero();
    Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();
    neighbours.for_each(i, model.re, [&](int j, double r) {
      if (r <= 0.0 || !in_pressure_stencil(particles, facing, i, j)) return;
      const Vec2 rij = particles.position[j] - ri;
      const double w = kernel_weight(r, model.re) / (r * r);
      sum += (particles.pressure[j] - pi) * w * rij;
      moment += w * rij * rij.transpose();
    });
    // The moment matrix is n0/d I on the full lattice; an ill-conditioned one (a particle nearly alone)
    // keeps the plain form.
    const double full = 1.0 / scale;
    const double det = moment(0, 0) * moment(1, 1) - moment(0, 1) * moment(1, 0);
    const Vec2 gradient =
        det > 0.01 * full * full
            ? Vec2(moment(1, 1) * sum.x() - moment(0, 1) * sum.y(), moment(0, 0) * sum.y() - moment(1, 0) * sum.x()) / det
            : Vec2(scale * sum);
    particles.velocity[i] = velocity_star[i] - dt / model.density * gradient;
  }
}

void move_fluid(Particles& particles, double dt) {
  const int n = static_cast<int>(particles.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i)
    if (particles.kind[i] == Kind::Fluid) particles.position[i] += dt * particles.velocity[i];
}

}  // namespace mpsfem::fluid
