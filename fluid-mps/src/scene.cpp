#include "mpsfem/fluid/scene.hpp"

#include <algorithm>
#include <cmath>

namespace mpsfem::fluid {

using cases::Bounds;
using cases::Section;

namespace {

Vec2 point(Section& section, const std::string& key) {
  const std::vector<double> xy = section.numbers(key, 2);
  return {xy[0], xy[1]};
}

void read_fluid(Section fluid, Scene& scene, bool read_time) {
  FluidSettings& s = scene.fluid;
  fluid.text("solver", {"mps"});
  s.spacing = fluid.number("spacing", Bounds::positive());
  s.density = fluid.number_or("density", s.density, Bounds::positive());
  s.kinematic_viscosity = fluid.number_or("kinematic_viscosity", s.kinematic_viscosity, Bounds::non_negative());
  if (fluid.has("gravity")) s.gravity = point(fluid, "gravity");
  s.gamma = fluid.number_or("gamma", s.gamma, Bounds::between(0.0, 1.0));
  s.compressibility = fluid.number_or("compressibility", s.compressibility, Bounds::non_negative());
  s.surface_pressure_depth = fluid.number_or("surface_pressure_depth", s.surface_pressure_depth, Bounds::between(0.0, 2.0));
  s.output_every = static_cast<int>(fluid.integer_or("output_every", s.output_every, Bounds::at_least(1)));
  s.collision_distance = fluid.number_or("collision_distance", s.collision_distance, Bounds::between(0.0, 1.0));
  s.collision_restitution = fluid.number_or("collision_restitution", s.collision_restitution, Bounds::between(0.0, 1.0));
  s.reorder_every = static_cast<int>(fluid.integer_or("reorder_every", s.reorder_every, Bounds::at_least(0)));
  s.neighbour_skin = fluid.number_or("neighbour_skin", s.neighbour_skin, Bounds::between(0.0, 1.0));
  s.pair_distance = fluid.number_or("pair_distance", s.pair_distance, Bounds::between(0.0, 1.5));
  s.pair_strength = fluid.number_or("pair_strength", s.pair_strength, Bounds::between(0.0, 1.0));
  s.shifting = fluid.number_or("shifting", s.shifting, Bounds::non_negative());

  TimeStepControl& t = s.time;
  t.courant_limit = fluid.number_or("courant", t.courant_limit, {0.0, 1.0, false, true});
  t.adaptive = fluid.flag_or("adaptive_time_step", false);
  t.min_dt = fluid.number_or("min_dt", t.min_dt, Bounds::positive());
  // Default: ten times the free-fall speed from the top of the tank.
  const double fall = std::sqrt(2.0 * std::max(s.gravity.norm(), 1.0) * std::max(scene.tank_height, s.spacing));
  t.max_speed = fluid.number_or("max_speed", 10.0 * fall, Bounds::positive());
  if (!read_time) t.dt = 0.0;

  if (auto radii = fluid.optional_table("radii")) {
    const Bounds at_least_one = Bounds::at_least(1.0);
    s.radius_number_density = radii->number_or("number_density", s.radius_number_density, at_least_one);
    s.radius_gradient = radii->number_or("gradient", s.radius_gradient, at_least_one);
    s.radius_divergence = radii->number_or("divergence", s.radius_divergence, at_least_one);
    s.radius_laplacian = radii->number_or("laplacian", s.radius_laplacian, at_least_one);
    radii->finish();
  }
  if (auto surface = fluid.optional_table("free_surface")) {
    FreeSurfaceThresholds& f = s.free_surface;
    f.asymmetry = surface->number_or("asymmetry", f.asymmetry, Bounds::positive());
    f.density = surface->number_or("density", f.density, Bounds::between(0.0, 1.0));
    f.density_alone = surface->number_or("density_alone", f.density_alone, Bounds::between(0.0, f.density));
    f.void_asymmetry = surface->number_or("void_asymmetry", f.void_asymmetry, Bounds::between(0.0, 1.0));
    surface->finish();
  }
  if (auto ppe = fluid.optional_table("ppe")) {
    std::vector<std::string> names = pressure_solver_names();
    s.ppe_solver = ppe->text_or("solver", s.ppe_solver, names);
    s.ppe_tolerance = ppe->number_or("tolerance", s.ppe_tolerance, {0.0, 1.0, false, false});
    s.ppe_max_iterations = static_cast<int>(ppe->integer_or("max_iterations", s.ppe_max_iterations, Bounds::at_least(1)));
    t.ppe_residual_limit = ppe->number_or("residual_limit", std::max(1e-3, 1e3 * s.ppe_tolerance), Bounds::positive());
    ppe->finish();
  }
  fluid.finish();
}

void read_tank(Section tank, Scene& scene) {
  scene.tank_width = tank.number("width", Bounds::positive());
  scene.tank_height = tank.number("height", Bounds::positive());
  tank.finish();
}

void read_water(Section water, Scene& scene) {
  for (Section& block : water.tables("blocks")) {
    const std::vector<double> x = block.numbers("x", 2), y = block.numbers("y", 2);
    if (!(x[0] < x[1])) block.fail("x", "expected [left, right] with left < right");
    if (!(y[0] < y[1])) block.fail("y", "expected [bottom, top] with bottom < top");
    scene.water.push_back({{x[0], y[0]}, {x[1], y[1]}});
    block.finish();
  }
  water.finish();
}

// Still-water depth at the paddle: the top of the water blocks that touch the left wall and the bottom.
double depth_at_paddle(const Scene& scene) {
  const double touch = 0.5 * scene.fluid.spacing;
  double depth = 0.0;
  for (const Rectangle& block : scene.water)
    if (block.lower.x() <= touch && block.lower.y() <= touch) depth = std::max(depth, block.upper.y());
  return depth;
}

void read_wavemaker(Section section, Scene& scene) {
  WavemakerSettings& w = scene.fluid.wavemaker;
  section.text("type", {"piston"});
  w.enabled = true;
  w.height = section.number("height", Bounds::positive());
  w.period = section.number("period", Bounds::positive());
  w.ramp_periods = section.number_or("ramp_periods", w.ramp_periods, Bounds::non_negative());
  w.second_order = section.flag_or("second_order", w.second_order);
  const double water_depth = depth_at_paddle(scene);
  if (!section.has("depth") && water_depth <= 0.0)
    section.fail("depth", "no [[water.blocks]] touches the paddle (x = 0) and the bottom: give depth");
  w.depth = section.number_or("depth", water_depth, Bounds::positive());
  if (max_paddle_excursion(w, scene.fluid.gravity.norm()) >= 0.5 * scene.tank_width)
    section.fail("height", "the paddle's stroke would sweep half the tank");
  section.finish();
}

void read_sponge(Section section, Scene& scene) {
  SpongeSettings& s = scene.fluid.sponge;
  s.enabled = true;
  const double length = section.number("length", {0.0, scene.tank_width, false, true});
  s.start = scene.tank_width - length;
  s.end = scene.tank_width;
  s.max_damping = section.number_or("damping", s.max_damping, Bounds::non_negative());
  section.finish();
}

void read_probe(Section probe, Scene& scene) {
  Probe p;
  p.name = probe.text("name");
  const std::string type = probe.text("type", {"pressure", "level", "front"});
  if (type == "pressure") {
    p.type = Probe::Type::Pressure;
    p.at = point(probe, "at");
  } else if (type == "level") {
    p.type = Probe::Type::Level;
    p.at = {probe.number("x"), 0.0};
  } else {
    p.type = Probe::Type::Front;
    p.at = {0.0, probe.number_or("floor", 0.0)};
  }
  scene.probes.push_back(p);
  probe.finish();
}

void read_body(Section body, Scene& scene) {
  Body b;
  b.name = body.text("name");
  b.flexible = body.flag_or("flexible", false);
  b.plate.start = point(body, "start");
  b.plate.end = point(body, "end");
  b.plate.thickness = body.number("thickness", Bounds::positive());
  if ((b.plate.end - b.plate.start).norm() < scene.fluid.spacing)
    body.fail("end", "the plate must be at least one particle spacing long");
  body.skip("material");
  body.skip("beam");
  scene.bodies.push_back(b);
  body.finish();
}

}  // namespace

Scene read_scene(cases::CaseFile& file, bool read_time) {
  Scene scene;
  read_tank(file.section("tank"), scene);
  read_fluid(file.section("fluid"), scene, read_time);
  if (auto water = file.optional_section("water")) read_water(*water, scene);
  if (auto wavemaker = file.optional_section("wavemaker")) read_wavemaker(*wavemaker, scene);
  if (auto sponge = file.optional_section("sponge")) read_sponge(*sponge, scene);
  for (Section& probe : file.sections("probes")) read_probe(probe, scene);
  for (Section& body : file.sections("bodies")) read_body(body, scene);
  if (read_time) {
    Section time = file.section("time");
    scene.end_time = time.number("end", Bounds::positive());
    scene.fluid.time.dt = time.number("dt", Bounds::positive());
    time.finish();
  }
  const double margin = 4.0 * scene.fluid.spacing;
  // Water follows the paddle left of x = 0: it must not count as escaped there.
  const double paddle_reach = max_paddle_excursion(scene.fluid.wavemaker, scene.fluid.gravity.norm());
  scene.fluid.domain_lower = {-margin - paddle_reach, -margin};
  scene.fluid.domain_upper = {scene.tank_width + margin, 1e30};
  return scene;
}

Scene read_wavemaker_scene(cases::CaseFile& file) {
  Scene scene;
  read_tank(file.section("tank"), scene);
  Section fluid = file.section("fluid");
  scene.fluid.spacing = fluid.number("spacing", Bounds::positive());
  if (fluid.has("gravity")) scene.fluid.gravity = point(fluid, "gravity");
  if (auto water = file.optional_section("water")) read_water(*water, scene);
  read_wavemaker(file.section("wavemaker"), scene);
  return scene;
}

Particles build_particles(const Scene& scene) {
  Particles particles;
  const double l0 = scene.fluid.spacing;
  // A paddle slides over the bottom: the bottom reaches its largest excursion plus three spacings
  // further left than the paddle's last dummy column (see add_tank_walls).
  const WavemakerSettings& wavemaker = scene.fluid.wavemaker;
  const double bottom_extension =
      wavemaker.enabled ? max_paddle_excursion(wavemaker, scene.fluid.gravity.norm()) + 3.0 * l0 : 0.0;
  add_tank_walls(particles, scene.tank_width, scene.tank_height, l0, bottom_extension);
  if (wavemaker.enabled) mark_paddle(particles);
  for (const Rectangle& block : scene.water) add_water_block(particles, block, l0);
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    clear_plate_region(particles, scene.bodies[b].plate, l0);
    add_plate(particles, scene.bodies[b].plate, l0, static_cast<int>(b));
  }
  return particles;
}

}  // namespace mpsfem::fluid
