#include "mpsfem/structure/load.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mpsfem/structure/assembly.hpp"

namespace mpsfem::structure {

double AnalyticLoad::factor(double t) const {
  switch (time_function) {
    case TimeFunction::Constant: return 1.0;
    case TimeFunction::Ramp: return std::min(t / ramp_time, 1.0);
    case TimeFunction::Sine: return std::sin(2.0 * std::numbers::pi * frequency * t);
  }
  return 1.0;
}

Eigen::VectorXd AnalyticLoad::at(const BeamModel& model, double t) const {
  Eigen::VectorXd load;
  if (kind == Kind::Uniform) {
    load = uniform_line_load(model, body, line_load);
  } else {
    load = Eigen::VectorXd::Zero(model.dof_count());
    load.segment<3>(kDofsPerNode * (model.first_node[body] + node)) = point_load;
  }
  return factor(t) * load;
}

}  // namespace mpsfem::structure
