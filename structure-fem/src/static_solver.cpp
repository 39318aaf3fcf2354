#include "mpsfem/structure/static_solver.hpp"

#include <fmt/format.h>
#include <limits>
#include <stdexcept>

#include "mpsfem/structure/sparse_cholesky.hpp"

namespace mpsfem::structure {

Eigen::VectorXd solve_static(const StructuralSystem& system, const Eigen::VectorXd& force, StaticSettings settings) {
  SparseCholesky factor;
  if (!system.nonlinear()) {
    factor.factorize(system.stiffness());
    return factor.solve(force);
  }
  Eigen::VectorXd y = Eigen::VectorXd::Zero(system.size());
  if (force.norm() == 0.0) return y;
  for (int increment = 1; increment <= settings.increments; ++increment) {
    const Eigen::VectorXd load = force * (static_cast<double>(increment) / settings.increments);
    double correction = std::numeric_limits<double>::infinity();
    for (int iteration = 0;; ++iteration) {
      const InternalForce internal = system.internal_force(y, true);
      const Eigen::VectorXd residual = load - internal.force;
      if (settings.newton.converged(residual.norm() / load.norm(), correction, y.norm())) break;
      if (iteration == settings.newton.max_iterations)
        throw std::runtime_error(fmt::format("static solve: Newton did not converge at load increment {}/{}",
                                             increment, settings.increments));
      factor.factorize(internal.tangent);
      const Eigen::VectorXd delta = factor.solve(residual);
      correction = delta.norm();
      y += delta;
    }
  }
  return y;
}

}  // namespace mpsfem::structure
