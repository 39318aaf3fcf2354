// Static equilibrium f_int(y) = F: one CHOLMOD solve for a linear system; for a
// nonlinear one the load is applied in equal increments, each solved by Newton.
#pragma once

#include <Eigen/Dense>

#include "mpsfem/structure/newmark.hpp"
#include "mpsfem/structure/system.hpp"

namespace mpsfem::structure {

struct StaticSettings {
  int increments = 10;
  NewtonSettings newton;  // ||F - f_int|| <= tolerance * ||F||
};

Eigen::VectorXd solve_static(const StructuralSystem& system, const Eigen::VectorXd& force, StaticSettings settings = {});

}  // namespace mpsfem::structure
