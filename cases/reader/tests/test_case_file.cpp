#include "mpsfem/case_file.hpp"

#include <gtest/gtest.h>

#include <functional>

using mpsfem::cases::Bounds;
using mpsfem::cases::CaseError;
using mpsfem::cases::CaseFile;

namespace {

std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CaseFile, ReadsTypedValuesWithDefaults) {
  CaseFile file = CaseFile::parse("[coupling]\nsubsteps = 5\ndt = 2e-4\nname = \"a\"\n", "demo.toml");
  auto coupling = file.section("coupling");
  EXPECT_EQ(coupling.integer("substeps", Bounds::at_least(1)), 5);
  EXPECT_DOUBLE_EQ(coupling.number("dt", Bounds::positive()), 2e-4);
  EXPECT_DOUBLE_EQ(coupling.number_or("end_time", 1.5), 1.5);
  EXPECT_EQ(coupling.text("name", {"a", "b"}), "a");
  EXPECT_NO_THROW(coupling.finish());
}

TEST(CaseFile, IntegersCountAsNumbers) {
  CaseFile file = CaseFile::parse("[tank]\nwidth = 2\n", "t.toml");
  auto tank = file.section("tank");
  EXPECT_DOUBLE_EQ(tank.number("width"), 2.0);
}

TEST(CaseFile, ErrorsNameFileKeyAndExpectation) {
  CaseFile file = CaseFile::parse("[coupling]\nsubsteps = 0\ndt = \"x\"\nsolver = \"fem\"\n", "c.toml");
  auto coupling = file.section("coupling");
  EXPECT_EQ(error_of([&] { coupling.integer("substeps", Bounds::at_least(1)); }),
            "c.toml: coupling.substeps: = 0: expected an integer >= 1");
  EXPECT_EQ(error_of([&] { coupling.number("dt"); }), "c.toml: coupling.dt: expected a number, got string");
  EXPECT_EQ(error_of([&] { coupling.number("missing", Bounds::positive()); }),
            "c.toml: coupling.missing: missing (expected a number > 0)");
  EXPECT_EQ(error_of([&] { coupling.text("solver", {"fem-beam", "rigid"}); }),
            "c.toml: coupling.solver: = \"fem\": expected one of \"fem-beam\", \"rigid\"");
}

TEST(CaseFile, UnknownKeyIsAnError) {
  CaseFile file = CaseFile::parse("[structure]\nthickness = 0.03\nthicknes = 0.02\n", "s.toml");
  auto structure = file.section("structure");
  structure.number("thickness");
  EXPECT_EQ(error_of([&] { structure.finish(); }),
            "s.toml: structure.thicknes: unknown key (this section reads: \"thickness\")");
}

TEST(CaseFile, ArraysOfTablesAndNestedTables) {
  CaseFile file = CaseFile::parse(
      "[[bodies]]\nname = \"plate\"\n[bodies.material]\nE = 1e7\n[[bodies]]\nname = \"gate\"\n", "b.toml");
  auto bodies = file.sections("bodies");
  ASSERT_EQ(bodies.size(), 2u);
  EXPECT_EQ(bodies[1].text("name"), "gate");
  auto material = bodies[0].table("material");
  EXPECT_EQ(error_of([&] { material.number("nu"); }), "b.toml: bodies[0].material.nu: missing (expected a number)");
}

TEST(CaseFile, NumberArraysAreCheckedItemByItem) {
  CaseFile file = CaseFile::parse("[probe]\nat = [1.0, -2.0]\n", "p.toml");
  auto probe = file.section("probe");
  EXPECT_EQ(error_of([&] { probe.numbers("at", 2, Bounds::non_negative()); }),
            "p.toml: probe.at[1]: = -2: expected a number >= 0");
  EXPECT_EQ(error_of([&] { probe.numbers("at", 3); }), "p.toml: probe.at: expected 3 numbers, got 2");
}

TEST(CaseFile, SyntaxErrorNamesLine) {
  const std::string message = error_of([] { CaseFile::parse("[a]\nb = \n", "bad.toml"); });
  EXPECT_EQ(message.rfind("bad.toml:2:", 0), 0u) << message;
}
