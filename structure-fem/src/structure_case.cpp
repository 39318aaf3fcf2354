#include "mpsfem/structure/structure_case.hpp"

#include <algorithm>
#include <initializer_list>
#include <map>
#include <string>

#include "mpsfem/structure/damping.hpp"

namespace mpsfem::structure {

namespace {

using cases::Bounds;
using cases::Section;

const std::map<std::string, AddedMassDirection> kAddedMassDirections = {{"normal", AddedMassDirection::Normal},
                                                                          {"all", AddedMassDirection::All},
                                                                          {"x", AddedMassDirection::X},
                                                                          {"y", AddedMassDirection::Y}};

const std::map<std::string, Support> kSupports = {
    {"clamped", Support::Clamped}, {"pinned", Support::Pinned}, {"roller", Support::Roller}, {"free", Support::Free}};

std::vector<std::string> keys_of(const auto& table) {
  std::vector<std::string> keys;
  for (const auto& entry : table) keys.push_back(entry.first);
  return keys;
}

Eigen::Vector2d point(Section& section, const std::string& key) {
  const std::vector<double> xy = section.numbers(key, 2);
  return {xy[0], xy[1]};
}

// A missing required key is most often a misspelt one: report any key outside `known`
// first (the error lists every key the section reads), before reading the values.
void unknown_keys_first(const Section& section, std::initializer_list<const char*> known) {
  Section probe = section;
  for (const char* key : known) probe.skip(key);
  probe.finish();
}

Material read_material(Section& section) {
  unknown_keys_first(section, {"E", "nu", "density"});
  Material m;
  m.E = section.number("E", Bounds::positive());
  m.nu = section.number("nu", {0.0, 0.5, true, false});
  m.density = section.number("density", Bounds::positive());
  section.finish();
  return m;
}

RayleighCoefficients read_damping(Section& beam) {
  const bool by_coefficients = beam.has("alpha1") || beam.has("alpha2");
  const bool by_ratios = beam.has("damping_ratios") || beam.has("damping_frequencies");
  if (by_coefficients && by_ratios)
    beam.fail(beam.has("damping_ratios") ? "damping_ratios" : "damping_frequencies",
              "give either alpha1/alpha2 or damping_ratios/damping_frequencies, not both");
  if (!by_ratios)
    return {beam.number_or("alpha1", 0.0, Bounds::non_negative()), beam.number_or("alpha2", 0.0, Bounds::non_negative())};
  const std::vector<double> ratios = beam.numbers("damping_ratios", 2, {0.0, 1.0, true, false});
  const std::vector<double> frequencies = beam.numbers("damping_frequencies", 2, Bounds::positive());
  if (frequencies[0] == frequencies[1]) beam.fail("damping_frequencies", "the two frequencies must differ");
  const RayleighCoefficients c = rayleigh_from_ratios(ratios[0], ratios[1], frequencies[0], frequencies[1]);
  if (c.mass < 0.0 || c.stiffness < 0.0)
    beam.fail("damping_ratios", "these ratios need a negative Rayleigh coefficient (alpha1 = " +
                                    std::to_string(c.mass) + ", alpha2 = " + std::to_string(c.stiffness) + ")");
  return c;
}

void read_beam(Section& beam, BodySpec& body) {
  unknown_keys_first(beam, {"elements", "start", "end", "nonlinear", "plane", "alpha1", "alpha2", "damping_ratios",
                            "damping_frequencies", "supports", "added_mass", "added_mass_direction"});
  body.elements = static_cast<int>(beam.integer("elements", Bounds::at_least(1)));
  body.start_support = kSupports.at(beam.text("start", keys_of(kSupports)));
  body.end_support = kSupports.at(beam.text("end", keys_of(kSupports)));
  for (Section& support : beam.tables("supports")) {  // [[bodies.beam.supports]]: node = i, type = "..."
    unknown_keys_first(support, {"node", "type"});
    const int node = static_cast<int>(support.integer("node", Bounds::between(0, static_cast<double>(body.elements))));
    body.node_supports.emplace_back(node, kSupports.at(support.text("type", keys_of(kSupports))));
    support.finish();
  }
  body.nonlinear = beam.flag_or("nonlinear", false);
  body.plane = beam.text("plane", {"stress", "strain"}) == "strain" ? PlaneModel::Strain : PlaneModel::Stress;
  body.damping = read_damping(beam);
  if (beam.has("added_mass_direction") && !beam.has("added_mass"))
    beam.fail("added_mass_direction", "needs added_mass (the added mass it directs)");
  body.added_mass = beam.number_or("added_mass", 0.0, Bounds::non_negative());
  if (beam.has("added_mass_direction"))
    body.added_mass_direction =
        kAddedMassDirections.at(beam.text("added_mass_direction", keys_of(kAddedMassDirections)));
  beam.finish();
}

std::vector<BodySpec> read_bodies(cases::CaseFile& file) {
  std::vector<BodySpec> bodies;
  for (Section& section : file.sections("bodies")) {
    if (!section.flag_or("flexible", false)) continue;  // a rigid body belongs to the fluid alone
    BodySpec body;
    body.name = section.text("name");
    for (const BodySpec& other : bodies)
      if (other.name == body.name) section.fail("name", "= \"" + body.name + "\": two flexible bodies share this name");
    body.start = point(section, "start");
    body.end = point(section, "end");
    if (body.start == body.end) section.fail("end", "equals start: a beam needs a length");
    body.thickness = section.number("thickness", Bounds::positive());
    Section material = section.table("material");
    body.material = read_material(material);
    Section beam = section.table("beam");
    read_beam(beam, body);
    bodies.push_back(std::move(body));
  }
  if (bodies.empty()) throw cases::CaseError(file.name() + ": bodies: no [[bodies]] with flexible = true");
  return bodies;
}

int body_index(Section& load, const std::vector<BodySpec>& bodies) {
  if (!load.has("body")) return 0;
  std::vector<std::string> names;
  for (const BodySpec& b : bodies) names.push_back(b.name);
  const std::string name = load.text("body", names);
  return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
}

AnalyticLoad read_load(Section& section, const std::vector<BodySpec>& bodies) {
  unknown_keys_first(section, {"type", "body", "q", "node", "force", "moment", "time", "ramp_time", "frequency"});
  AnalyticLoad load;
  load.body = body_index(section, bodies);
  if (section.text("type", {"uniform", "point"}) == "uniform") {
    load.kind = AnalyticLoad::Kind::Uniform;
    load.line_load = point(section, "q");
  } else {
    load.kind = AnalyticLoad::Kind::Point;
    load.node = static_cast<int>(section.integer("node", Bounds::between(0, bodies[load.body].elements)));
    const Eigen::Vector2d force = point(section, "force");
    load.point_load = {force.x(), force.y(), section.number_or("moment", 0.0)};
  }
  const std::string time = section.text_or("time", "constant", {"constant", "ramp", "sine"});
  if (time == "ramp") {
    load.time_function = TimeFunction::Ramp;
    load.ramp_time = section.number("ramp_time", Bounds::positive());
  } else if (time == "sine") {
    load.time_function = TimeFunction::Sine;
    load.frequency = section.number("frequency", Bounds::positive());
  }
  section.finish();
  return load;
}

}  // namespace

StructureCase read_structure_case(cases::CaseFile& file, bool standalone) {
  StructureCase out;
  out.bodies = read_bodies(file);

  // [structure] may be left out: every key has a default.
  if (std::optional<Section> structure = file.optional_section("structure")) {
    structure->text_or("solver", "fem-beam", {"fem-beam"});
    out.newmark.beta = structure->number_or("newmark_beta", 0.25, Bounds::positive());
    out.newmark.gamma = structure->number_or("newmark_gamma", 0.5, Bounds::positive());
    out.newton.tolerance = structure->number_or("tolerance", 1e-8, Bounds::positive());
    out.newton.max_iterations = static_cast<int>(structure->integer_or("max_iterations", 30, Bounds::at_least(1)));
    out.energy_growth_limit = structure->number_or("energy_growth_limit", out.energy_growth_limit, Bounds::positive());
    if (structure->has("gravity")) out.gravity = point(*structure, "gravity");
    if (std::optional<Section> load = structure->optional_table("load")) out.load = read_load(*load, out.bodies);
    structure->finish();
  }

  if (standalone) {
    Section time = file.section("time");
    out.time = TimeSpan{time.number("end", Bounds::positive()), time.number("dt", Bounds::positive())};
  }
  return out;
}

}  // namespace mpsfem::structure
