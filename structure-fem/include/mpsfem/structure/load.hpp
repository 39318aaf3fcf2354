// Analytic loads for standalone runs ([structure.load]): a uniform line load on a body
// or a point force/moment at one of its nodes, scaled by a time function.
#pragma once

#include <Eigen/Dense>

#include "mpsfem/structure/beam_model.hpp"

namespace mpsfem::structure {

// constant: 1. ramp: min(t / ramp_time, 1). sine: sin(2 pi frequency t).
enum class TimeFunction { Constant, Ramp, Sine };

struct AnalyticLoad {
  enum class Kind { Uniform, Point };
  Kind kind = Kind::Uniform;
  int body = 0;
  Eigen::Vector2d line_load = Eigen::Vector2d::Zero();  // uniform: [qx, qy] N/m per m depth
  int node = 0;                                          // point: node index within the body
  Eigen::Vector3d point_load = Eigen::Vector3d::Zero();  // point: [Fx, Fy, Mz] per m depth
  TimeFunction time_function = TimeFunction::Constant;
  double ramp_time = 0.0;
  double frequency = 0.0;

  double factor(double t) const;
  // Full nodal load vector at time t (consistent nodal forces for the line load).
  Eigen::VectorXd at(const BeamModel& model, double t) const;
};

}  // namespace mpsfem::structure
