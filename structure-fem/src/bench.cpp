// mpsfem-structure-bench: wall time per Newmark step of a cantilever strip under a
// sinusoidal tip load (large enough to bend the nonlinear beam visibly), for several
// mesh sizes, linear and corotational.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "mpsfem/structure/structure_solver.hpp"

namespace {

using namespace mpsfem::structure;

struct Timing {
  double microseconds_per_step;
  double iterations_per_step;
};

Timing time_steps(int elements, bool nonlinear, int steps) {
  BodySpec body;
  body.name = "strip";
  body.start = {0.0, 0.0};
  body.end = {1.0, 0.0};
  body.thickness = 0.01;
  body.material = {2.0e11, 0.3, 7800.0};
  body.elements = elements;
  body.start_support = Support::Clamped;
  body.end_support = Support::Free;
  body.nonlinear = nonlinear;
  StructureSolver solver({body}, {}, {}, Eigen::Vector2d::Zero());
  const double dt = 1e-4;
  Eigen::VectorXd load = Eigen::VectorXd::Zero(solver.model().dof_count());
  solver.start(dt, load);
  const int tip = kDofsPerNode * elements + 1;
  const double amplitude = 2.0 * section_of(body).EI;  // P L^2 / EI = 2
  const auto begin = std::chrono::steady_clock::now();
  long iterations = 0;
  for (int n = 1; n <= steps; ++n) {
    load[tip] = -amplitude * std::sin(2 * std::numbers::pi * 5.0 * n * dt);
    iterations += solver.advance(dt, load).iterations;
  }
  const std::chrono::duration<double, std::micro> elapsed = std::chrono::steady_clock::now() - begin;
  return {elapsed.count() / steps, static_cast<double>(iterations) / steps};
}

}  // namespace

int main() {
  fmt::print("{:>9} {:>12} {:>14} {:>16}\n", "elements", "formulation", "us_per_step", "newton_per_step");
  for (int elements : {10, 50, 200, 1000})
    for (bool nonlinear : {false, true}) {
      const Timing t = time_steps(elements, nonlinear, elements >= 1000 ? 100 : 400);
      fmt::print("{:>9} {:>12} {:>14.1f} {:>16.2f}\n", elements, nonlinear ? "corotational" : "linear",
                 t.microseconds_per_step, t.iterations_per_step);
    }
}
