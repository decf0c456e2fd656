// Length units: parsing, naming, and detection from the skeleton's leg chain.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/units.h"
#include "importers/bvh_reader.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

constexpr double kCmu = 0.0254 / 0.45;

TEST(ParseLengthUnit, Names) {
  EXPECT_EQ(ParseLengthUnit("m"), 1.0);
  EXPECT_EQ(ParseLengthUnit("cm"), 0.01);
  EXPECT_EQ(ParseLengthUnit("mm"), 0.001);
  EXPECT_EQ(ParseLengthUnit("in"), 0.0254);
  EXPECT_EQ(ParseLengthUnit("ft"), 0.3048);
  EXPECT_EQ(ParseLengthUnit("cmu"), kCmu);
}

TEST(ParseLengthUnit, Numbers) {
  EXPECT_EQ(ParseLengthUnit("0.01"), 0.01);
  EXPECT_EQ(ParseLengthUnit("1"), 1.0);
  EXPECT_EQ(ParseLengthUnit("2.5e-2"), 0.025);
}

TEST(ParseLengthUnit, RejectsBadValues) {
  for (const char* bad : {"-1", "abc", "0", "", "-0.01", "0.0", "cm ", " 0.01", "0.01x", "1e999",
                          "inf", "nan", "centimetres"}) {
    EXPECT_EQ(ParseLengthUnit(bad), std::nullopt) << "'" << bad << "'";
  }
}

TEST(LengthUnitName, KnownAndCustom) {
  EXPECT_EQ(LengthUnitName(1.0), "m");
  EXPECT_EQ(LengthUnitName(0.01), "cm");
  EXPECT_EQ(LengthUnitName(0.001), "mm");
  EXPECT_EQ(LengthUnitName(0.0254), "in");
  EXPECT_EQ(LengthUnitName(0.3048), "ft");
  EXPECT_EQ(LengthUnitName(kCmu), "cmu");
  EXPECT_EQ(LengthUnitName(0.02), "custom");
  EXPECT_EQ(LengthUnitName(0.011), "custom");
  for (const LengthUnit& unit : kLengthUnits) {
    EXPECT_EQ(ParseLengthUnit(unit.name), unit.metres);
    EXPECT_EQ(LengthUnitName(unit.metres), unit.name);
  }
}

// ---- detection on constructed files -----------------------------------------------------------

std::string FormatNumber(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

// `text` with every OFFSET and the first three values of each frame line (the root position
// channels, as in TinyBvh) multiplied by `factor`.
std::string ScaleBvh(const std::string& text, double factor) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  bool in_motion = false;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (first == "OFFSET") {
      const size_t indent = line.find_first_not_of('\t');
      out << line.substr(0, indent) << "OFFSET";
      double value;
      while (words >> value) out << ' ' << FormatNumber(value * factor);
    } else if (in_motion) {
      double value = std::stod(first);
      out << FormatNumber(value * factor);
      for (int k = 1; words >> value; ++k)
        out << ' ' << FormatNumber(k < 3 ? value * factor : value);
    } else {
      out << line;
      if (first == "Frame") in_motion = true;  // "Frame Time:" precedes the frame lines
    }
    out << '\n';
  }
  return out.str();
}

UnitDetection DetectFromText(const std::string& text) {
  auto raw = ParseBvh(text, "units.bvh");
  EXPECT_TRUE(raw.ok()) << raw.error().message;
  if (!raw.ok()) return {};
  EXPECT_EQ(raw->skeletons.size(), 1u);
  auto skeleton = Skeleton::Build(raw->skeletons[0], 1.0);
  EXPECT_TRUE(skeleton.ok());
  if (!skeleton.ok()) return {};
  const Motion motion(raw->frame_count, raw->channel_count, raw->frame_time, raw->values);
  return DetectUnit(*skeleton, motion);
}

TEST(ScaleBvh, ScalesOffsetsAndRootPositions) {
  const std::string scaled = ScaleBvh(test::TinyBvh(2), 10.0);
  auto raw = ParseBvh(scaled, "scaled.bvh");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  EXPECT_DOUBLE_EQ(raw->skeletons[0].joints[1].offset.y, 200.0);   // Chest, 20 cm
  EXPECT_DOUBLE_EQ(raw->skeletons[0].joints[4].offset.y, -450.0);  // LeftLeg
  EXPECT_FLOAT_EQ(raw->values[1], 1000.0f);                        // Hips Yposition 100
  EXPECT_FLOAT_EQ(raw->values[3], 1.5f);  // rotations unchanged: (3 * 7) % 40 - 20 + 0.5
}

// The tiny BVH's leg: LeftUpLeg 10 + LeftLeg 45 + LeftFoot 45 + toe |(0,-5,12)| 13 = 113 cm.
TEST(DetectUnit, TinyBvhInCentimetres) {
  const UnitDetection d = DetectFromText(test::TinyBvh(5));
  EXPECT_EQ(d.unit, "cm");
  EXPECT_EQ(d.metres_per_unit, 0.01);
  EXPECT_NEAR(d.leg_length, 113.0, 1e-3);
  EXPECT_EQ(d.method, "leg chain 113 file units = 1.130 m");
}

TEST(DetectUnit, TinyBvhInMetres) {
  const UnitDetection d = DetectFromText(ScaleBvh(test::TinyBvh(5), 0.01));
  EXPECT_EQ(d.unit, "m");
  EXPECT_EQ(d.metres_per_unit, 1.0);
  EXPECT_NEAR(d.leg_length, 1.13, 1e-5);
}

TEST(DetectUnit, TinyBvhInMillimetres) {
  const UnitDetection d = DetectFromText(ScaleBvh(test::TinyBvh(5), 10.0));
  EXPECT_EQ(d.unit, "mm");
  EXPECT_EQ(d.metres_per_unit, 0.001);
  EXPECT_NEAR(d.leg_length, 1130.0, 1e-2);
}

TEST(DetectUnit, TinyBvhInInches) {
  // 44.5 in: also a plausible 0.445 m in centimetres, but the inch is nearer one metre.
  const UnitDetection d = DetectFromText(ScaleBvh(test::TinyBvh(5), 1.0 / 2.54));
  EXPECT_EQ(d.unit, "in");
  EXPECT_EQ(d.metres_per_unit, 0.0254);
  EXPECT_NEAR(d.leg_length, 113.0 / 2.54, 1e-3);
}

TEST(DetectUnit, TinyBvhInFeet) {
  const UnitDetection d = DetectFromText(ScaleBvh(test::TinyBvh(5), 1.0 / 30.48));
  EXPECT_EQ(d.unit, "ft");
  EXPECT_EQ(d.metres_per_unit, 0.3048);
}

// A CMU-style hierarchy (LHipJoint/RHipJoint) in ASF units: the leg chain is
// 2.614 + 7.108 + 8.152 + 2 (toe) = 19.87 units = 1.12 m.
std::string CmuStyleBvh(const std::string& left_hip, const std::string& right_hip) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n"
      " CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n";
  for (int side = 0; side < 2; ++side) {
    const std::string x = side == 0 ? "" : "-";
    const std::string prefix = side == 0 ? "Left" : "Right";
    text += " JOINT " + (side == 0 ? left_hip : right_hip) +
            "\n {\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n"
            "  JOINT " +
            prefix + "UpLeg\n  {\n   OFFSET " + x +
            "1.7 -1.9 0.58\n"
            "   CHANNELS 3 Zrotation Yrotation Xrotation\n"
            "   JOINT " +
            prefix + "Leg\n   {\n    OFFSET " + x +
            "2.43 -6.68 0\n"
            "    CHANNELS 3 Zrotation Yrotation Xrotation\n"
            "    JOINT " +
            prefix + "Foot\n    {\n     OFFSET " + x +
            "2.79 -7.66 0\n"
            "     CHANNELS 3 Zrotation Yrotation Xrotation\n"
            "     End Site\n     {\n      OFFSET 0 0 2\n     }\n    }\n   }\n  }\n }\n";
  }
  text +=
      " JOINT LowerBack\n {\n  OFFSET 0 2 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n"
      "  End Site\n  {\n   OFFSET 0 10 0\n  }\n }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: .0083333\n";
  for (int f = 0; f < 2; ++f) {
    text += std::to_string(f) + " 17.5 0 0 0 0";
    for (int c = 6; c < 33; ++c) text += " 0";
    text += "\n";
  }
  return text;
}

TEST(DetectUnit, CmuJointNames) {
  const UnitDetection d = DetectFromText(CmuStyleBvh("LHipJoint", "RHipJoint"));
  EXPECT_EQ(d.unit, "cmu");
  EXPECT_DOUBLE_EQ(d.metres_per_unit, kCmu);
  EXPECT_NEAR(d.leg_length, 19.874, 1e-2);
  EXPECT_NE(d.method.find("CMU joint names (LHipJoint, RHipJoint)"), std::string::npos) << d.method;
}

TEST(DetectUnit, SameLengthsWithoutCmuNamesReadAsInches) {
  // The CMU unit is only 2.2 times the inch: without the names the leg reads as 0.50 m in inches.
  const UnitDetection d = DetectFromText(CmuStyleBvh("LeftHipJoint", "RightHipJoint"));
  EXPECT_EQ(d.unit, "in");
  EXPECT_NEAR(d.leg_length, 19.874, 1e-2);
}

TEST(DetectUnit, CmuNamesWithImplausibleCmuLegUseLength) {
  // The same hierarchy in centimetres (leg 113.2): as CMU units that would be a 6.4 m leg.
  const UnitDetection d =
      DetectFromText(ScaleBvh(CmuStyleBvh("LHipJoint", "RHipJoint"), 113.2 / 19.874));
  EXPECT_EQ(d.unit, "cm");
  EXPECT_NEAR(d.leg_length, 113.2, 0.1);
}

TEST(DetectUnit, NoLegBranchFallsBackToMetres) {
  const std::string chain =
      "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n"
      "JOINT Spine\n{\nOFFSET 0 30 0\nCHANNELS 1 Zrotation\n"
      "JOINT Head\n{\nOFFSET 0 40 0\nCHANNELS 1 Zrotation\nEnd Site\n{\nOFFSET 0 10 0\n}\n}\n}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.04\n0 90 0 10 -10\n";
  const UnitDetection d = DetectFromText(chain);
  EXPECT_EQ(d.unit, "m");
  EXPECT_EQ(d.metres_per_unit, 1.0);
  EXPECT_EQ(d.leg_length, 0.0);
  EXPECT_EQ(d.method, "no leg chain; assumed metres; override with --scale");
}

// A VR tracker export: a root, a head and two hands. The hands are the lowest leaves and hang
// 2.732 units from the root, which measured as a leg would read as feet (2.732 ft = 0.83 m).
TEST(DetectUnit, TrackerWithoutLegsIsNotMeasuredAsALeg) {
  const std::string tracker =
      "HIERARCHY\nROOT Root\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition "
      "Yrotation Xrotation Zrotation\n"
      "JOINT Head\n{\nOFFSET 0 0.25 0\nCHANNELS 3 Yrotation Xrotation Zrotation\n"
      "End Site\n{\nOFFSET 0 0.1 0\n}\n}\n"
      "JOINT LeftHand\n{\nOFFSET 0.9 -2.579 0\nCHANNELS 3 Yrotation Xrotation Zrotation\n"
      "End Site\n{\nOFFSET 0 0 0\n}\n}\n"
      "JOINT RightHand\n{\nOFFSET -0.9 -2.579 0\nCHANNELS 3 Yrotation Xrotation Zrotation\n"
      "End Site\n{\nOFFSET 0 0 0\n}\n}\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.011111\n"
      "0 1.6 0 0 0 0 0 0 0 0 0 0 0 0 0\n0.1 1.6 0 5 0 0 0 0 0 0 0 0 0 0 0\n";
  const UnitDetection d = DetectFromText(tracker);
  EXPECT_EQ(d.unit, "m");
  EXPECT_EQ(d.metres_per_unit, 1.0);
  EXPECT_EQ(d.leg_length, 0.0);
  EXPECT_EQ(d.method, "no leg chain; assumed metres; override with --scale");
}

TEST(DetectUnit, LegFittingNoUnitFallsBackToCentimetres) {
  const UnitDetection huge = DetectFromText(ScaleBvh(test::TinyBvh(3), 1e4));
  EXPECT_EQ(huge.unit, "cm");
  EXPECT_EQ(huge.metres_per_unit, 0.01);
  EXPECT_NEAR(huge.leg_length, 1.13e6, 10.0);
  EXPECT_EQ(huge.method,
            "leg chain 1.13e+06 file units fits no known unit; assumed centimetres (override with "
            "--scale)");
  const UnitDetection tiny = DetectFromText(ScaleBvh(test::TinyBvh(3), 1e-4));
  EXPECT_EQ(tiny.unit, "cm");
  EXPECT_NE(tiny.method.find("fits no known unit"), std::string::npos) << tiny.method;
}

TEST(MeasureLegChain, EmptyMotionMeasuresNothing) {
  auto raw = ParseBvh(test::TinyBvh(1), "tiny.bvh");
  ASSERT_TRUE(raw.ok());
  auto skeleton = Skeleton::Build(raw->skeletons[0]);
  ASSERT_TRUE(skeleton.ok());
  EXPECT_EQ(MeasureLegChain(*skeleton, Motion(0, skeleton->channel_count(), 0.01, {})), 0.0);
  const Motion one(1, raw->channel_count, raw->frame_time, raw->values);
  EXPECT_NEAR(MeasureLegChain(*skeleton, one), 113.0, 1e-3);
}

// ---- the sample corpus ------------------------------------------------------------------------

TEST(DetectUnit, SampleCorpus) {
  const auto files = test::SampleBvhFiles();
  if (files.empty()) GTEST_SKIP() << "no sample corpus at " << test::SamplesDir();
  const std::map<std::string, std::string> expected = {
      {"cmu", "cmu"}, {"cmu-3dsmax", "cmu"}, {"bandai1", "cm"}, {"misc", "cm"}};
  std::map<std::string, int> checked;
  for (const auto& path : files) {
    const std::string folder = path.parent_path().filename().string();
    const auto want = expected.find(folder);
    if (want == expected.end()) continue;
    SCOPED_TRACE(path.string());
    auto raw = ReadBvhFile(path.string());
    ASSERT_TRUE(raw.ok()) << raw.error().message;
    ASSERT_EQ(raw->skeletons.size(), 1u);
    auto skeleton = Skeleton::Build(raw->skeletons[0], 1.0);
    ASSERT_TRUE(skeleton.ok()) << skeleton.error().message;
    const Motion motion(raw->frame_count, raw->channel_count, raw->frame_time, raw->values);
    const UnitDetection d = DetectUnit(*skeleton, motion);
    EXPECT_EQ(d.unit, want->second) << d.method;
    EXPECT_GT(d.leg_length * d.metres_per_unit, 0.35) << d.method;
    EXPECT_LT(d.leg_length * d.metres_per_unit, 1.7) << d.method;
    ++checked[folder];
  }
  int total = 0;
  for (const auto& [folder, count] : checked) total += count;
  EXPECT_GT(total, 0) << "the corpus has none of cmu/, cmu-3dsmax/, bandai1/, misc/";
}

}  // namespace
}  // namespace mogra
