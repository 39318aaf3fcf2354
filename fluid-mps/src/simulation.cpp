#include "mpsfem/fluid/simulation.hpp"

#include "mpsfem/fluid/number_density.hpp"
#include "mpsfem/fluid/pair_stabilization.hpp"
#include "mpsfem/fluid/pressure_gradient.hpp"
#include "mpsfem/fluid/viscosity.hpp"
#include "mpsfem/fluid/wall_condition.hpp"

#include <algorithm>
#include <chrono>

namespace mpsfem::fluid {

namespace {

class Stopwatch {
 public:
  double lap_ms() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

Simulation::Simulation(const FluidSettings& settings, Particles particles, double time, long steps)
    : settings_(settings),
      radii_(settings.radii()),
      lattice_(lattice_constants(settings.spacing, radii_)),
      particles_(std::move(particles)),
      paddle_(settings.wavemaker, settings.gravity.norm(), particles_, time),
      solver_(make_pressure_solver(settings.ppe_solver, settings.ppe_tolerance, settings.ppe_max_iterations)),
      time_(time),
      steps_(steps) {}

void Simulation::find_neighbours(double dt) {
  const auto& positions = particles_.position;
  const bool reorder = settings_.reorder_every > 0 && steps_ % settings_.reorder_every == 0;
  if (!reorder && !rebuild_neighbours_ && neighbours_.covers(positions)) {
    neighbours_.refresh(positions);
    return;
  }
  double fastest = 0.0;
  for (const Vec2& v : particles_.velocity) fastest = std::max(fastest, v.norm());
  double skin = settings_.neighbour_skin * settings_.spacing;
  if (0.5 * skin < 2.0 * fastest * dt) skin = 0.0;  // used up within two steps: not worth its longer list
  if (reorder) {
    // Neighbours in memory stay neighbours in space: fewer cache misses in every loop. The order comes from cells
    // of one size whatever the skin, so that the skin changes no sum.
    cells_.build(positions, search_cell_size(radii_.largest()));
    particles_.permute(cells_.order());
  }
  cells_.build(positions, search_cell_size(radii_.largest() + skin));
  neighbours_.build(positions, cells_, radii_.largest_short(), radii_.largest(), skin);
  rebuild_neighbours_ = false;
  ++neighbour_builds_;
}

void Simulation::assemble_pressure_system(double dt, StepReport& report) {
  Stopwatch watch;
  find_neighbours(dt);
  report.ms_neighbours = watch.lap_ms();

  compute_number_density(particles_, neighbours_, radii_.number_density);
  // A face particle's solid neighbours sum to the half lattice's asymmetry; a quarter of it is still a direction.
  const double face_asymmetry = lattice_.surface_asymmetry * lattice_.n0_number_density / kDimensions;
  mark_wall_condition(particles_, neighbours_, {radii_.number_density, radii_.laplacian, 0.25 * face_asymmetry,
                       1.5 * settings_.spacing, 0.5 * settings_.spacing},
                      facing_);
  detect_free_surface(particles_, neighbours_,
                      {radii_.number_density, lattice_.n0_number_density, lattice_.surface_asymmetry,
                       settings_.free_surface, radii_.laplacian, lattice_.n0_laplacian,
                       lattice_.surface_asymmetry_laplacian});
  assign_surface_pressure(particles_,
                          settings_.density * settings_.gravity.norm() * settings_.surface_pressure_depth * settings_.spacing);
  intermediate_velocity(particles_, neighbours_,
                        {radii_.laplacian, lattice_.n0_laplacian, lattice_.lambda, settings_.kinematic_viscosity,
                         settings_.gravity},
                        dt, velocity_star_);
  apply_collisions(particles_, neighbours_,
                   {settings_.collision_distance * settings_.spacing, settings_.collision_restitution}, velocity_star_);
  report.ms_rest += watch.lap_ms();

  assemble_pressure_poisson(particles_, neighbours_, facing_, velocity_star_,
                            {radii_.laplacian, lattice_.n0_laplacian, lattice_.lambda, radii_.divergence,
                             lattice_.n0_divergence, lattice_.n0_number_density, 3.0 * settings_.spacing,
                             settings_.density, settings_.gamma,
                             settings_.compressibility, settings_.gravity, settings_.time.dt},
                            dt, poisson_);
  const auto& unknowns = poisson_.particle_of_unknown;
  report.unknowns = static_cast<int>(unknowns.size());
  pressure_unknowns_.resize(report.unknowns);
  for (int k = 0; k < report.unknowns; ++k) pressure_unknowns_[k] = particles_.pressure[unknowns[k]];  // warm start
  report.ms_assembly = watch.lap_ms();
}

StepReport Simulation::step(double dt) {
  StepReport report;
  report.dt = dt;
  assemble_pressure_system(dt, report);
  Stopwatch watch;
  const auto& unknowns = poisson_.particle_of_unknown;
  // Ids let a solver that keeps its preconditioner between steps follow the unknowns through reordering.
  unknown_ids_.resize(report.unknowns);
  for (int k = 0; k < report.unknowns; ++k) unknown_ids_[k] = particles_.id[unknowns[k]];
  solver_->set_unknown_ids(unknown_ids_);
  report.ppe = solver_->solve(poisson_.matrix, poisson_.rhs, pressure_unknowns_);
  report.ms_solve = watch.lap_ms();
  check_pressure_residual(settings_.time, report.ppe.residual, report.ppe.iterations, solver_->name(), steps_, time_);

  for (int k = 0; k < report.unknowns; ++k) particles_.pressure[unknowns[k]] = pressure_unknowns_[k];
  // Shifts come from this step's arrangement (the neighbour distances are those of r^n) and are added after the move.
  // Both they and the pair term act per nominal step ([time] dt), however an interval is cut into steps.
  const double nominal_dt = settings_.time.dt;
  ShiftingModel shifting{settings_.shifting, radii_.number_density, lattice_.n0_number_density, settings_.spacing,
                         radii_.laplacian};
  shifting.step_fraction = std::min(1.0, dt / nominal_dt);
  particle_shifts(particles_, neighbours_, shifting, shifts_);
  correct_velocity(particles_, neighbours_, facing_, {radii_.gradient, lattice_.n0_gradient, settings_.density},
                   velocity_star_, dt);
  stabilize_pairs(particles_, neighbours_,
                  {settings_.pair_distance * settings_.spacing, settings_.pair_strength, radii_.number_density, nominal_dt},
                  dt);
  move_fluid(particles_, dt);
  for (std::size_t i = 0; i < shifts_.size(); ++i) particles_.position[i] += shifts_[i];
  apply_sponge(settings_.sponge, particles_, dt);  // damps V^{n+1}: the next step starts from it
  // Body particles move with their prescribed velocity (zero for fixed walls).
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (particles_.kind[i] != Kind::Fluid) particles_.position[i] += dt * particles_.velocity[i];
  paddle_.move(particles_, time_ + dt);  // exactly at X(t + dt), with X'(t + dt) for the next step

  time_ += dt;
  ++steps_;
  remove_escaped(report);
  check_particles(settings_.time, particles_, settings_.spacing, dt, steps_, time_);
  report.ms_rest += watch.lap_ms();
  return report;
}

StepReport Simulation::advance(double interval) {
  // A run resumed from a snapshot starts with a new pressure solver, which keeps nothing of earlier solves (cg-amg:
  // its hierarchy); the run that wrote the snapshot takes a new one at the same step, so that the two go on bit for
  // bit.
  if (steps_ % settings_.output_every == 0)
    solver_ = make_pressure_solver(settings_.ppe_solver, settings_.ppe_tolerance, settings_.ppe_max_iterations);
  if (!settings_.time.adaptive) return step(interval);
  const long first_step = steps_;
  StepReport total;
  total.pieces = 0;
  double remaining = interval, piece = interval;
  while (remaining > 1e-9 * interval) {
    piece = std::min(piece, remaining);
    const State before = save();
    StepReport r;
    try {
      r = step(piece);
    } catch (const CourantLimitExceeded& e) {
      if (0.5 * piece < settings_.time.min_dt) throw;
      restore(before);
      piece *= 0.5;
      total.retry_reason = e.what();
      continue;
    }
    remaining -= piece;
    ++total.pieces;
    total.ppe.iterations += r.ppe.iterations;
    total.ppe.residual = std::max(total.ppe.residual, r.ppe.residual);
    total.ppe.ms_setup += r.ppe.ms_setup;
    total.ppe.fresh_setup = total.ppe.fresh_setup || r.ppe.fresh_setup;
    total.unknowns = r.unknowns;
    total.removed += r.removed;
    total.ms_neighbours += r.ms_neighbours;
    total.ms_assembly += r.ms_assembly;
    total.ms_solve += r.ms_solve;
    total.ms_rest += r.ms_rest;
  }
  total.dt = interval;
  steps_ = first_step + 1;
  return total;
}

void Simulation::restore(const State& state) {
  particles_ = state.particles;
  time_ = state.time;
  steps_ = state.steps;
  rebuild_neighbours_ = true;  // the list may be of the particles in another order
}

void Simulation::remove_escaped(StepReport& report) {
  std::vector<std::uint8_t> keep(particles_.size(), 1);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Vec2& p = particles_.position[i];
    const bool inside = (p.array() >= settings_.domain_lower.array()).all() &&
                        (p.array() <= settings_.domain_upper.array()).all();
    if (particles_.kind[i] == Kind::Fluid && !inside) {
      keep[i] = 0;
      ++report.removed;
    }
  }
  if (report.removed > 0) particles_.keep(keep);
}

}  // namespace mpsfem::fluid
