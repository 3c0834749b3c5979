#include "conetrack/io/body_model_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "testing/body_fixtures.h"
#include "testing/testing.h"

namespace conetrack::io {
namespace {

using conetrack::testing::SourceDir;
using conetrack::testing::TempDir;

std::filesystem::path DefaultModelPath() { return SourceDir() / "models/body/sidenbladh.yaml"; }

std::string DefaultModelText() {
  std::ifstream in(DefaultModelPath());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int LineAt(const std::string& text, size_t pos) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

struct Edited {
  std::string text;
  int line = 0;  // where the replacement starts
};

// The default model with the first `before` after `anchor` replaced by `after`.
Edited Edit(const std::string& anchor, const std::string& before, const std::string& after) {
  std::string text = DefaultModelText();
  const size_t a = text.find(anchor);
  EXPECT_NE(a, std::string::npos) << anchor;
  const size_t pos = text.find(before, a);
  EXPECT_NE(pos, std::string::npos) << before;
  text.replace(pos, before.size(), after);
  return {text, LineAt(text, pos)};
}

// Line of the first occurrence of `needle` in `text`.
int LineOf(const std::string& text, const std::string& needle) {
  const size_t pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  return LineAt(text, pos);
}

InputError ParseError(const std::string& text) {
  try {
    ParseBodyModelYaml(text, "models/body/x.yaml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return InputError("");
}

// The error names the file and the line, then the problem.
void ExpectError(const std::string& text, int line, const std::string& problem) {
  const InputError e = ParseError(text);
  EXPECT_EQ(e.file(), "models/body/x.yaml");
  EXPECT_EQ(e.line(), line) << e.what();
  const std::string prefix =
      line > 0 ? "models/body/x.yaml:" + std::to_string(line) + ": " : "models/body/x.yaml: ";
  EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  EXPECT_NE(std::string(e.what()).find(problem), std::string::npos)
      << "\n  message: " << e.what() << "\n  expected: " << problem;
}

// The error is `offset` lines below the edit.
void ExpectLineAfterEdit(const Edited& edited, int offset, const std::string& problem) {
  ExpectError(edited.text, edited.line + offset, problem);
}

// The error is on the line of the edit.
void ExpectError(const Edited& edited, const std::string& problem) {
  ExpectError(edited.text, edited.line, problem);
}

TEST(BodyModelIo, ReadsTheDefaultModel) {
  const body::BodyModel m = ReadBodyModel(DefaultModelPath());
  EXPECT_EQ(m.name(), "sidenbladh");
  EXPECT_EQ(m.NumDofs(), 25);
  EXPECT_EQ(m.NumParts(), 14);
  EXPECT_EQ(std::count_if(m.parts().begin(), m.parts().end(),
                          [](const body::Part& p) { return p.optional; }),
            4);
  EXPECT_EQ(m.global_rotation_dof(), 3);
  EXPECT_EQ(m.global_translation_dofs().size(), 3u);

  const body::Part& shin = m.part(m.RequirePart("left_shin"));
  EXPECT_EQ(shin.parent, m.RequirePart("left_thigh"));
  EXPECT_EQ(shin.length, 420);
  EXPECT_EQ(shin.radius_proximal, 55);
  EXPECT_EQ(shin.radius_distal, 40);
  EXPECT_EQ(shin.offset, Eigen::Vector3d(0, 0, -430));
  // The foot direction [0, 0.94, -0.34] is normalised.
  const body::Part& foot = m.part(m.RequirePart("right_foot"));
  EXPECT_NEAR(foot.direction.norm(), 1.0, 1e-15);
  EXPECT_NEAR(foot.direction.y() / foot.direction.z(), 0.94 / -0.34, 1e-12);
  EXPECT_TRUE(foot.optional);
  EXPECT_TRUE(foot.dofs.empty());

  const body::Dof& neck = m.dof(m.RequireDof("neck_flexion"));
  EXPECT_EQ(neck.type, body::DofType::kRevolute);
  EXPECT_EQ(neck.axis, -Eigen::Vector3d::UnitX());
  EXPECT_EQ(neck.min, -0.70);
  EXPECT_EQ(neck.max, 0.90);
  const body::Dof& tx = m.dof(m.RequireDof("global_tx"));
  EXPECT_EQ(tx.type, body::DofType::kPrismatic);
  EXPECT_TRUE(std::isinf(tx.min) && tx.min < 0 && std::isinf(tx.max));
  EXPECT_EQ(m.dof(m.RequireDof("global_ry")).type, body::DofType::kRotationVector);

  ASSERT_EQ(m.joints().size(), 15u);
  const body::NamedJoint& thorax = m.joints()[1];
  EXPECT_EQ(thorax.name, "thorax");
  EXPECT_EQ(thorax.in_part, Eigen::Vector3d(0, 0, 520));  // distal end of the torso
  EXPECT_EQ(m.joints()[0].in_part, Eigen::Vector3d::Zero());
}

TEST(BodyModelIo, WithoutOptionalPartsKeepsTenPartsAndAllDofs) {
  BodyModelReadOptions options;
  options.optional_parts = false;
  const body::BodyModel m = ReadBodyModel(DefaultModelPath(), options);
  EXPECT_EQ(m.NumParts(), 10);
  EXPECT_EQ(m.NumDofs(), 25);
  EXPECT_EQ(m.PartIndex("left_hand"), -1);
  EXPECT_EQ(m.PartIndex("right_foot"), -1);
}

TEST(BodyModelIo, ScalesToAHeight) {
  const body::BodyModel original = ReadBodyModel(DefaultModelPath());
  BodyModelReadOptions options;
  options.height_mm = 1850;
  const body::BodyModel tall = ReadBodyModel(DefaultModelPath(), options);
  EXPECT_NEAR(tall.StandingHeight(), 1850, 1e-9);
  const double factor = 1850 / original.StandingHeight();
  EXPECT_NEAR(tall.part(0).length, 520 * factor, 1e-9);
  EXPECT_NEAR(tall.part(tall.RequirePart("left_shin")).radius_distal, 40 * factor, 1e-9);
  // Angles are not scaled.
  EXPECT_EQ(tall.dof(tall.RequireDof("left_knee")).max, 2.60);

  // The height is the whole subject's, even when the feet are left out.
  options.optional_parts = false;
  const body::BodyModel no_feet = ReadBodyModel(DefaultModelPath(), options);
  EXPECT_NEAR(no_feet.part(0).length, 520 * factor, 1e-9);

  options.height_mm = -5;
  EXPECT_THROW(ReadBodyModel(DefaultModelPath(), options), InputError);
}

void ExpectSameModel(const body::BodyModel& a, const body::BodyModel& b) {
  EXPECT_EQ(a.name(), b.name());
  ASSERT_EQ(a.NumParts(), b.NumParts());
  ASSERT_EQ(a.NumDofs(), b.NumDofs());
  for (int i = 0; i < a.NumParts(); ++i) {
    const body::Part &p = a.part(i), &q = b.part(i);
    EXPECT_EQ(p.name, q.name);
    EXPECT_EQ(p.parent, q.parent);
    EXPECT_EQ(p.offset, q.offset) << p.name;
    EXPECT_EQ(p.direction, q.direction) << p.name;
    EXPECT_EQ(p.length, q.length);
    EXPECT_EQ(p.radius_proximal, q.radius_proximal);
    EXPECT_EQ(p.radius_distal, q.radius_distal);
    EXPECT_EQ(p.optional, q.optional);
    EXPECT_EQ(p.dofs, q.dofs);
  }
  for (int i = 0; i < a.NumDofs(); ++i) {
    const body::Dof &d = a.dof(i), &e = b.dof(i);
    EXPECT_EQ(d.name, e.name);
    EXPECT_EQ(d.type, e.type);
    EXPECT_EQ(d.axis, e.axis) << d.name;
    EXPECT_EQ(d.min, e.min) << d.name;
    EXPECT_EQ(d.max, e.max) << d.name;
    EXPECT_EQ(d.part, e.part);
  }
  ASSERT_EQ(a.joints().size(), b.joints().size());
  for (size_t j = 0; j < a.joints().size(); ++j) {
    EXPECT_EQ(a.joints()[j].name, b.joints()[j].name);
    EXPECT_EQ(a.joints()[j].part, b.joints()[j].part);
    EXPECT_EQ(a.joints()[j].in_part, b.joints()[j].in_part) << a.joints()[j].name;
  }
}

TEST(BodyModelIo, YamlRoundTripIsExact) {
  const body::BodyModel m = ReadBodyModel(DefaultModelPath());
  ExpectSameModel(m, ParseBodyModelYaml(BodyModelToYaml(m), "written"));

  BodyModelReadOptions options;
  options.height_mm = 1777.7;  // awkward numbers everywhere
  const body::BodyModel scaled = ReadBodyModel(DefaultModelPath(), options);
  ExpectSameModel(scaled, ParseBodyModelYaml(BodyModelToYaml(scaled), "written"));

  // Oblique axes, one-sided limits, a joint at an arbitrary point, a name
  // that needs quoting.
  body::BodyModel::Spec spec = conetrack::testing::TestBodySpec();
  spec.name = "odd: name";
  body::Dof& elbow = spec.dofs[spec.parts[4].dofs[0]];
  elbow.axis = Eigen::Vector3d(0.3, -0.4, 0.5).normalized();
  elbow.min = 0.1;
  elbow.max = std::numeric_limits<double>::infinity();
  spec.joints[2].in_part = Eigen::Vector3d(1.0 / 3.0, -0.1, 250.125);
  const body::BodyModel odd = body::BodyModel::Create(spec);
  ExpectSameModel(odd, ParseBodyModelYaml(BodyModelToYaml(odd), "written"));
}

TEST(BodyModelIo, MissingFile) {
  try {
    ReadBodyModel("/nonexistent/model.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/model.yaml");
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

TEST(BodyModelIo, YamlSyntaxErrorGivesItsLine) {
  ExpectError("name: x\nparts:\n  - name: torso\n    offset: [0, 0\n", 5, "YAML syntax error");
  ExpectError("name: a\nname2: [1, 2]]\n", 2, "YAML syntax error");
  ExpectError("", 0, "empty");
}

TEST(BodyModelIo, MissingField) {
  std::string text = Edit("name: left_shin", "    length: 420\n", "").text;
  ExpectError(text, LineOf(text, "- name: left_shin"), "part 'left_shin': missing field 'length'");
  text = Edit("name: head", "    offset: [0, 0, 520]\n", "").text;
  ExpectError(text, LineOf(text, "- name: head"), "part 'head': missing field 'offset'");
  ExpectError(Edit("name: right_elbow", "axis: x, ", ""),
              "DOF 'right_elbow': missing field 'axis'");
  text = Edit("name: right_forearm", "    parent: right_upper_arm\n", "").text;
  ExpectError(text, LineOf(text, "- name: right_forearm"), "missing field 'parent'");
}

TEST(BodyModelIo, WrongTypes) {
  ExpectError(Edit("name: left_shin", "length: 420", "length: abc"),
              "part 'left_shin': length must be a number (got 'abc')");
  ExpectError(Edit("name: left_shin", "offset: [0, 0, -430]", "offset: [0, zero, -430]"),
              "part 'left_shin': offset[1] must be a number (got 'zero')");
  ExpectError(Edit("name: left_shin", "offset: [0, 0, -430]", "offset: [0, -430]"),
              "offset must be a list of 3 numbers");
  ExpectError(Edit("name: left_knee", "max: 2.60", "max: [2]"),
              "DOF 'left_knee': max must be a number (got a list)");
  ExpectError(Edit("name: right_hand", "optional: true", "optional: maybe"),
              "part 'right_hand': optional must be true or false (got 'maybe')");
  ExpectError("name: x\nparts: 3\njoints: []\n", 2, "parts must be a list (got '3')");
  ExpectError("name: x\nparts:\n  - torso\njoints: []\n", 3,
              "part #1: expected a map with keys name, parent, offset");
}

TEST(BodyModelIo, NonPositiveSizes) {
  ExpectError(Edit("name: left_shin", "radius_distal: 40", "radius_distal: -3"),
              "part 'left_shin': radius_distal must be > 0 mm (got -3)");
  ExpectError(Edit("name: left_shin", "length: 420", "length: 0"),
              "part 'left_shin': length must be > 0 mm (got 0)");
  ExpectError(Edit("name: torso", "radius_proximal: 130", "radius_proximal: -0.5"),
              "part 'torso': radius_proximal must be > 0 mm (got -0.5)");
  ExpectError(Edit("name: torso", "length: 520", "length: .inf"),
              "part 'torso': length must be a finite number");
}

TEST(BodyModelIo, UnknownOrMisplacedParent) {
  ExpectError(Edit("name: left_shin", "parent: left_thigh", "parent: left_thig"),
              "part 'left_shin': unknown parent part 'left_thig' (the model has: torso, head,");
  ExpectError(Edit("name: right_forearm", "parent: right_upper_arm", "parent: right_hand"),
              "part 'right_forearm': parent 'right_hand' must be listed before 'right_forearm'");
  ExpectError(
      Edit("name: torso", "    offset: [0, 0, 0]", "    parent: head\n    offset: [0, 0, 0]"),
      "the first part is the root and has no parent");
}

TEST(BodyModelIo, UnknownPartInJoint) {
  ExpectError(Edit("{name: left_knee, part:", "part: left_shin", "part: left_shinn"),
              "joint 'left_knee': unknown part 'left_shinn'");
}

TEST(BodyModelIo, UnknownAndDuplicateNames) {
  Edited edit = Edit("name: left_forearm", "{name: left_elbow,", "{name: right_elbow,");
  ExpectError(edit, "DOF name 'right_elbow' is used twice (first at line " +
                        std::to_string(LineOf(edit.text, "{name: right_elbow")) + ")");
  edit = Edit("name: left_forearm", "  - name: left_hand", "  - name: right_hand");
  ExpectError(edit, "part name 'right_hand' is used twice (first at line " +
                        std::to_string(LineOf(edit.text, "- name: right_hand")) + ")");
  ExpectError(Edit("joints:", "{name: left_knee,", "{name: left_knees,"),
              "unknown joint 'left_knees' (expected one of the 15 HumanEva joints: pelvis, thorax");
  ExpectError(Edit("joints:", "{name: left_knee,", "{name: left_hip,"),
              "joint 'left_hip' is given twice");
  const std::string text =
      Edit("joints:", "  - {name: left_knee, part: left_shin, at: proximal}\n", "").text;
  ExpectError(text, LineOf(text, "  - {name: pelvis"), "joint 'left_knee' is missing");
}

TEST(BodyModelIo, UnknownKeysAreTypos) {
  ExpectError(Edit("name: left_shin", "length: 420", "lenght: 420"),
              "part 'left_shin': unknown key 'lenght' (expected one of: name, parent, offset,");
  ExpectError(Edit("name: left_knee", "max: 2.60", "maximum: 2.60"),
              "DOF 'left_knee': unknown key 'maximum'");
  ExpectLineAfterEdit(Edit("name: sidenbladh", "name: sidenbladh", "name: sidenbladh\nversion: 2"),
                      1, "unknown key 'version' (expected one of: name, parts, joints)");
  ExpectLineAfterEdit(Edit("name: left_shin", "length: 420", "length: 420\n    length: 421"), 1,
                      "key 'length' is given twice");
}

TEST(BodyModelIo, BadAxisAndType) {
  ExpectError(Edit("name: left_knee", "axis: -x", "axis: w"),
              "DOF 'left_knee': axis must be x, y, z, -x, -y, -z or [x, y, z] (got 'w')");
  ExpectError(Edit("name: left_knee", "axis: -x", "axis: [0, 0, 0]"),
              "DOF 'left_knee': axis must not be the zero vector");
  ExpectError(Edit("name: left_shin", "direction: [0, 0, -1]", "direction: [0, 0, 0]"),
              "part 'left_shin': direction must not be the zero vector");
  ExpectError(Edit("name: left_knee", "axis: -x", "type: hinge, axis: -x"),
              "DOF 'left_knee': type must be revolute, prismatic or rotation_vector (got 'hinge')");
  ExpectError(Edit("name: left_knee", "min: 0.0", "min: 3.0"),
              "DOF 'left_knee': min must be <= max (got min 3, max 2.6)");
}

TEST(BodyModelIo, VectorAxesAreNormalised) {
  const body::BodyModel m =
      ParseBodyModelYaml(Edit("name: left_knee", "axis: -x", "axis: [0, 3, 4]").text, "x.yaml");
  EXPECT_TRUE(m.dof(m.RequireDof("left_knee")).axis.isApprox(Eigen::Vector3d(0, 0.6, 0.8), 1e-15));
}

TEST(BodyModelIo, ErrorsFromBodyModelCreateGetFileAndLine) {
  // Valid syntax, but BodyModel::Create refuses prismatic DOFs off the root.
  ExpectError(Edit("name: right_forearm", "{name: right_elbow, axis: x",
                   "{name: right_elbow, type: prismatic, axis: x"),
              "DOF 'right_elbow': prismatic DOFs are allowed on the root only");
  // A required part below an optional one.
  const std::string text =
      Edit("name: right_hand", "optional: true",
           "optional: true\n  - name: finger\n    parent: right_hand\n    offset: [0, 0, -170]\n"
           "    direction: [0, 0, -1]\n    length: 50\n    radius_proximal: 10\n"
           "    radius_distal: 8")
          .text;
  ExpectError(text, LineOf(text, "- name: finger"),
              "part 'finger': a child of optional part 'right_hand' must be optional too");
}

TEST(BodyModelIo, ReadErrorsNameThePath) {
  TempDir dir;
  const Edited edit = Edit("name: left_shin", "radius_distal: 40", "radius_distal: -3");
  conetrack::testing::WriteTextFile(dir / "bad.yaml", edit.text);
  try {
    ReadBodyModel(dir / "bad.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "bad.yaml").string());
    EXPECT_EQ(e.line(), edit.line);
    EXPECT_NE(std::string(e.what()).find("radius_distal must be > 0 mm (got -3)"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace conetrack::io
