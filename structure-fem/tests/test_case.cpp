// Case-file reading: strict keys, and the hydrostatic plate benchmark built from a case.
#include <gtest/gtest.h>

#include <cmath>

#include "beam_fixtures.hpp"
#include "mpsfem/case_file.hpp"
#include "mpsfem/structure/assembly.hpp"
#include "mpsfem/structure/static_solver.hpp"
#include "mpsfem/structure/structure_case.hpp"
#include "mpsfem/structure/system.hpp"

namespace mpsfem::structure {
namespace {

// Water 2 m deep on a clamped-clamped aluminium plate, plane strain, nu = 0.34
// (cases/reference/hydrostatic_plate/README.md).
const std::string kPlateCase = R"(
[time]
end = 0.01
dt = 1e-4

[structure]
solver = "fem-beam"
gravity = [0.0, -9.81]

[structure.load]
type = "uniform"
body = "plate"
q = [0.0, -19620.0]   # rho_f g H_w = 1000 * 9.81 * 2.0

[[bodies]]
name = "wall"
flexible = false
start = [0.0, 0.0]
end = [0.0, 2.0]
thickness = 0.1

[[bodies]]
name = "plate"
flexible = true
start = [0.0, 0.0]
end = [1.0, 0.0]
thickness = 0.05
[bodies.material]
E = 67.5e9
nu = 0.34
density = 2700.0
[bodies.beam]
elements = 20
start = "clamped"
end = "clamped"
plane = "strain"
[bodies.fluid]
particles = 3
)";

std::string error_of(const std::string& text) {
  try {
    cases::CaseFile file = cases::CaseFile::parse(text, "plate.toml");
    read_structure_case(file, true);
  } catch (const cases::CaseError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

TEST(StructureCase, HydrostaticPlateMidspanDeflection) {
  cases::CaseFile file = cases::CaseFile::parse(kPlateCase, "plate.toml");
  const StructureCase setup = read_structure_case(file, true);
  ASSERT_EQ(setup.bodies.size(), 1u);  // the rigid wall is the fluid's
  const BeamModel model(setup.bodies);
  const BeamSystem system(model);
  const Eigen::VectorXd load = setup.load->at(model, 0.0) + gravity_load(model, setup.gravity);
  const Eigen::VectorXd y = system.expand(solve_static(system, system.restrict(load)));
  const double midspan = y[kDofsPerNode * 10 + 1];
  RecordProperty("midspan", testing::figure(midspan));
  EXPECT_NEAR(midspan / -6.860e-5, 1.0, 0.005);  // README value: water + plate weight, nu = 0.34
  const double D = 67.5e9 * std::pow(0.05, 3) / (12 * (1 - 0.34 * 0.34));
  const double q = 1000 * 9.81 * 2.0 + 2700 * 9.81 * 0.05;
  EXPECT_NEAR(midspan / (-q / (384 * D)), 1.0, 0.005);
}

TEST(StructureCase, MisspeltBeamKeyNamesFileAndKey) {
  const std::string message = error_of(replaced(kPlateCase, "plane = \"strain\"", "plane = \"strain\"\nelments = 4"));
  EXPECT_NE(message.find("plate.toml: bodies[1].beam.elments: unknown key"), std::string::npos) << message;
}

// A misspelt required key: the error names the misspelling, not the key that is then missing.
TEST(StructureCase, MisspeltRequiredKeyIsReportedAsUnknown) {
  std::string message = error_of(replaced(kPlateCase, "elements = ", "elments = "));
  EXPECT_NE(message.find("plate.toml: bodies[1].beam.elments: unknown key (this section reads: "), std::string::npos)
      << message;
  EXPECT_NE(message.find("elements"), std::string::npos) << message;
  message = error_of(replaced(kPlateCase, "density = ", "densty = "));
  EXPECT_NE(message.find("plate.toml: bodies[1].material.densty: unknown key"), std::string::npos) << message;
}

TEST(StructureCase, BadSupportNamesTheChoices) {
  const std::string message = error_of(replaced(kPlateCase, "end = \"clamped\"", "end = \"hinged\""));
  EXPECT_NE(message.find("plate.toml: bodies[1].beam.end: = \"hinged\": expected one of"), std::string::npos) << message;
}

TEST(StructureCase, DampingGivenTwiceIsAnError) {
  const std::string message = error_of(replaced(
      kPlateCase, "plane = \"strain\"", "plane = \"strain\"\nalpha1 = 0.1\ndamping_ratios = [0.01, 0.01]\n"
                                        "damping_frequencies = [10.0, 100.0]"));
  EXPECT_NE(message.find("plate.toml: bodies[1].beam.damping_ratios: give either"), std::string::npos) << message;
}

TEST(StructureCase, MisspeltStructureKeyIsAnError) {
  const std::string message = error_of(replaced(kPlateCase, "solver = \"fem-beam\"", "solver = \"fem-beam\"\nnewmark_beat = 0.3"));
  EXPECT_NE(message.find("plate.toml: structure.newmark_beat: unknown key"), std::string::npos) << message;
}

TEST(StructureCase, InteriorSupportNodeMustLieOnTheBody) {
  const std::string support = "plane = \"strain\"\n[[bodies.beam.supports]]\nnode = 21\ntype = \"pinned\"";
  const std::string message = error_of(replaced(kPlateCase, "plane = \"strain\"", support));
  EXPECT_NE(message.find("plate.toml: bodies[1].beam.supports[0].node: = 21: expected an integer in [0, 20]"), std::string::npos)
      << message;
  const std::string good = "plane = \"strain\"\n[[bodies.beam.supports]]\nnode = 10\ntype = \"pinned\"";
  EXPECT_EQ(error_of(replaced(kPlateCase, "plane = \"strain\"", good)), "");
}

}  // namespace
}  // namespace mpsfem::structure
