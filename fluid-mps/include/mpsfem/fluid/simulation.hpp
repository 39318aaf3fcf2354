// One MPS time step (paper section 2.1) over a particle set:
//   neighbours -> number density, wall condition and free surface -> V* (viscosity, gravity, collisions)
//   -> pressure Poisson equation (fluid and wet solid particles) -> pressure-gradient correction, pair
//   stabilisation and move -> particle shifting.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"
#include "mpsfem/fluid/collision.hpp"
#include "mpsfem/fluid/free_surface.hpp"
#include "mpsfem/fluid/kernel.hpp"
#include "mpsfem/fluid/particle_shifting.hpp"
#include "mpsfem/fluid/pressure_gradient.hpp"
#include "mpsfem/fluid/ppe_solvers.hpp"
#include "mpsfem/fluid/pressure_poisson.hpp"
#include "mpsfem/fluid/sponge.hpp"
#include "mpsfem/fluid/time_step.hpp"
#include "mpsfem/fluid/wavemaker.hpp"

#include <memory>
#include <string>

namespace mpsfem::fluid {

struct FluidSettings {
  double spacing = 0.01;              // l0, m
  double density = 1000.0;            // kg/m^3
  double kinematic_viscosity = 1e-6;  // m^2/s
  Vec2 gravity{0.0, -9.81};
  // Radii in spacings, per model.
  double radius_number_density = 2.1, radius_gradient = 2.1, radius_divergence = 2.1, radius_laplacian = 4.0;
  double gamma = 0.01;
  double compressibility = 1e-12;  // 1/Pa
  // Free-surface particles sit about half a spacing below the surface they stand for: their Dirichlet pressure is
  // rho |g| (this depth); 0 gives the paper's p = 0 (see CASE.md: without it the surface row is laterally unstable).
  double surface_pressure_depth = 0.5;  // in spacings
  FreeSurfaceThresholds free_surface;
  double collision_distance = 0.5;  // in spacings; 0: no collision model (not in the paper; see CASE.md)
  double collision_restitution = 0.2;
  double pair_distance = 0.9;  // in spacings; 0: no pair stabilisation (pair_stabilization.hpp)
  double pair_strength = 1.0;
  double shifting = 0.01;  // coefficient A of particle shifting (particle_shifting.hpp); 0: off
  std::string ppe_solver = default_pressure_solver();  // see ppe_solvers.hpp and CASE.md
  double ppe_tolerance = 1e-6;  // relative residual; the pressure to 7e-9 of its converged value (CASE.md)
  int ppe_max_iterations = 2000;
  int reorder_every = 20;  // steps between reorderings of the particles by cell
  // Skin of the neighbour list, in spacings (cell_list.hpp): a list serves the steps after it until a particle has
  // moved half of it. A step whose fastest particle would use up the skin in under two steps builds without one.
  double neighbour_skin = 0.1;
  int output_every = 100;  // steps between particle snapshots, the run's restart points (see advance())
  TimeStepControl time{2e-4, false, 0.2, 10.0, 1e-7, 1e-3};
  // Fluid particles that leave this box are removed (the particle count only ever drops).
  Vec2 domain_lower{-1e30, -1e30};
  Vec2 domain_upper{1e30, 1e30};
  WavemakerSettings wavemaker;  // the tank's left wall as a piston paddle (off by default)
  SpongeSettings sponge;        // damping layer at the tank's far end (off by default)

  Radii radii() const {
    return Radii::in_spacings(spacing, radius_number_density, radius_gradient, radius_divergence, radius_laplacian);
  }
};

struct StepReport {
  double dt = 0.0;
  SolveReport ppe;
  int unknowns = 0;
  std::size_t removed = 0;
  // Wall-clock milliseconds per phase.
  double ms_neighbours = 0.0, ms_assembly = 0.0, ms_solve = 0.0, ms_rest = 0.0;
  // advance(): the steps the interval took (1 unless a step broke the Courant limit) and the last such diagnosis.
  int pieces = 1;
  std::string retry_reason;
};

class Simulation {
 public:
  // `time`, `steps`: where the particles are in the run (a run resumed from a restart file starts there).
  Simulation(const FluidSettings& settings, Particles particles, double time = 0.0, long steps = 0);

  // Advances by dt (choose it with next_time_step()). Wall and dummy particles of bodies
  // move with the velocity they hold. Throws SimulationError with a diagnosis.
  StepReport step(double dt);
  // The first part of step(dt): neighbours (and the reordering now and then), the free surface, V*, and the
  // pressure Poisson system with its warm start, in pressure_system() and pressure_warm_start(); times and the
  // unknown count go into report. step() calls it; the solver benchmark calls it alone, on a copy it then drops.
  void assemble_pressure_system(double dt, StepReport& report);
  const PoissonSystem& pressure_system() const { return poisson_; }
  const Eigen::VectorXd& pressure_warm_start() const { return pressure_unknowns_; }
  // Advances by `interval`, counted as one step: one MPS step, or, where a step breaks the Courant limit and
  // the settings are adaptive, that step taken again from its start as two of half the size (and so on, down to
  // [time] min_dt), until the interval is covered. Body particles keep the velocity they hold throughout, so a
  // coupled substep ends where the coupler puts the body. The report sums the pieces (ppe: the worst residual,
  // the iterations summed); without adaptive settings this is step(interval). An interval that starts at a restart
  // point (steps() a multiple of output_every) starts with a new pressure solver, as a run resumed there does.
  StepReport advance(double interval);
  double next_time_step() const { return choose_time_step(settings_.time, particles_, settings_.spacing); }

  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }
  const FluidSettings& settings() const { return settings_; }
  const Radii& radii() const { return radii_; }
  const LatticeConstants& lattice() const { return lattice_; }
  double time() const { return time_; }
  long steps() const { return steps_; }
  std::size_t neighbour_bytes() const { return neighbours_.bytes(); }
  // Of the last step, taken at the arrangement it started from (before its move): the neighbour list with its
  // distances, and the solid particles' facing directions (wall_condition.hpp).
  const NeighbourList& neighbours() const { return neighbours_; }
  const std::vector<Vec2>& facing() const { return facing_; }

  // Everything a step depends on, at a step boundary, so that a coupled run can compute a window again
  // (implicit coupling: protocol/SPEC.md, "Repeated windows"). The rest is rebuilt from it by every step:
  // cell and neighbour lists, the Poisson system, V*, and the pressure unknowns with their ids (the warm
  // start is read from Particles::pressure). The pressure solver is left as it is: the cg-amg hierarchy it
  // may keep is only a preconditioner, so with cg-amg a repeated step matches the first to the PPE tolerance,
  // with the other solvers bit for bit.
  struct State {
    Particles particles;  // their order too: the reordering every reorder_every steps starts from it
    double time = 0.0;
    long steps = 0;
  };
  State save() const { return {particles_, time_, steps_}; }
  void restore(const State& state);
  long neighbour_builds() const { return neighbour_builds_; }  // neighbour lists built so far (the others refreshed)

 private:
  void find_neighbours(double dt);
  void remove_escaped(StepReport& report);

  FluidSettings settings_;
  Radii radii_;
  LatticeConstants lattice_;
  Particles particles_;
  PistonPaddle paddle_;  // after particles_: built from them
  std::unique_ptr<PressureSolver> solver_;
  CellList cells_;
  NeighbourList neighbours_;
  PoissonSystem poisson_;
  std::vector<Vec2> velocity_star_;
  std::vector<Vec2> shifts_;
  std::vector<Vec2> facing_;  // of the solid particles, this step (wall_condition.hpp)
  Eigen::VectorXd pressure_unknowns_;
  std::vector<std::int64_t> unknown_ids_;
  double time_ = 0.0;
  long steps_ = 0;
  bool rebuild_neighbours_ = true;
  long neighbour_builds_ = 0;
};

}  // namespace mpsfem::fluid
