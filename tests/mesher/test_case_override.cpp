// Overrides of a case file's keys (case_override.hpp): their values read back as given, they
// replace the file's own or add a missing table, and the key's one check applies to them with
// the override's origin in the message where a file value gets file:line.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hymesh/case_file.hpp"
#include "hymesh/case_override.hpp"
#include "hymesh/error.hpp"

using namespace hymesh;

namespace {
const std::string kFile = std::string(HYMESH_SOURCE_DIR) + "/cases/naca0012/case.toml";
const std::string kBody = "[[body]]\nfile = \"naca0012_blunt.dat\"\n";

std::string error_of(const std::string& text, const std::vector<CaseOverride>& o = {}) {
  try {
    parse_case(text, kFile, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CaseOverride, ValuesReadBackAsGiven) {
  const std::vector<CaseOverride> o{
      CaseOverride::number("mesh", "aspect_ratio_limit", 8.0, "--a"),
      CaseOverride::number("mesh", "min_spacing", 0.1 + 0.2, "--b"),
      CaseOverride::string("mesh", "output", "mixed", "--c")};
  const Case c = parse_case(kBody + "[mesh]\naspect_ratio_limit = 2\n", kFile, o);
  EXPECT_EQ(c.mesh.tree.aspect_ratio_limit, 8.0);  // the file's 2 replaced
  EXPECT_EQ(c.mesh.tree.min_spacing, 0.1 + 0.2);   // bit for bit, in a table the file lacks a key of
  EXPECT_EQ(c.mesh.output, OutputForm::mixed);
  const std::vector<CaseOverride> one{CaseOverride::number("mesh", "min_spacing", 1e-7, "--b")};
  const Case added = parse_case(kBody, kFile, one);
  EXPECT_EQ(added.mesh.tree.min_spacing, 1e-7);  // the [mesh] table made for it
}

TEST(CaseOverride, TextFormsAreTomlValues) {
  const std::vector<double> v{1.5, 2000.0, 1e-300};
  EXPECT_EQ(CaseOverride::numbers("adapt", "complexities", v, "--x").value, "[1.5, 2000, 1e-300]");
  EXPECT_EQ(CaseOverride::string("t", "k", "a\"b\\c", "--x").value, "\"a\\\"b\\\\c\"");
  EXPECT_EQ(CaseOverride::boolean("t", "k", true, "--x").value, "true");
  EXPECT_EQ(CaseOverride::integer("t", "k", -3, "--x").value, "-3");
}

// One check, one bound, one message: the file's value is named by file:line, the override's by
// its origin, and the text after the place is the same.
TEST(CaseOverride, TheKeysCheckAppliesWithTheOriginNamed) {
  const std::string in_file = error_of(kBody + "[mesh]\naspect_ratio_limit = 200\n");
  const std::string given = error_of(kBody, {CaseOverride::number("mesh", "aspect_ratio_limit", 200.0,
                                                                  "--aspect-ratio-limit")});
  EXPECT_EQ(in_file.rfind(kFile + ":4: ", 0), 0u) << in_file;
  EXPECT_EQ(given.rfind("--aspect-ratio-limit: ", 0), 0u) << given;
  EXPECT_EQ(in_file.substr(in_file.find(": ") + 2), given.substr(given.find(": ") + 2));
  EXPECT_NE(given.find("between 1 and 128"), std::string::npos) << given;
  // The tree's own precondition is that check too.
  SplitTreeOptions t;
  t.aspect_ratio_limit = 0.5;
  EXPECT_THROW(max_level_difference(t), InputError);
  // A value that is no TOML is named by its origin as well.
  const std::string bad = error_of(kBody, {CaseOverride{"mesh", "output", "mixed", "--output-form"}});
  EXPECT_EQ(bad.rfind("--output-form", 0), 0u) << bad;
}
