// Accepted BVH syntax: whitespace and line-ending variants, number forms, keyword case, brace
// placement, channel layouts and several ROOTs.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "tests/parser/bvh_test_util.h"
#include "tests/support/test_support.h"

namespace mogra::parser_test {
namespace {

using CT = ChannelType;

#define ASSERT_PARSES(var, text)         \
  auto var = ParseBvh((text), "ok.bvh"); \
  ASSERT_TRUE(var.ok()) << var.error().message

std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// A file whose only joint carries `channels` (and an End Site), with one frame of `values`.
std::string OneJoint(const std::string& channels, const std::string& values,
                     const std::string& frame_time = "0.04") {
  return "HIERARCHY\nROOT Hips\n{\n\tOFFSET 1 2 3\n\tCHANNELS " + channels +
         "\n\tEnd Site\n\t{\n\t\tOFFSET 0 1 0\n\t}\n}\nMOTION\nFrames: 1\nFrame Time: " +
         frame_time + "\n" + values + "\n";
}

// test::TinyBvh(): Hips (6 channels) and 8 joints with 3 each.
constexpr int kTinyChannels = 30;
constexpr size_t kTinyJoints = 9;

TEST(BvhAccept, TinyFile) {
  ASSERT_PARSES(raw, test::TinyBvh(3));
  ASSERT_EQ(raw->skeletons.size(), 1u);
  const auto& joints = raw->skeletons[0].joints;
  ASSERT_EQ(joints.size(), kTinyJoints);
  const std::vector<std::string> names = {"Hips",       "Chest",    "Head",
                                          "LeftUpLeg",  "LeftLeg",  "LeftFoot",
                                          "RightUpLeg", "RightLeg", "RightFoot"};
  const std::vector<int32_t> parents = {-1, 0, 1, 0, 3, 4, 0, 6, 7};
  for (size_t j = 0; j < joints.size(); ++j) {
    EXPECT_EQ(joints[j].name, names[j]);
    EXPECT_EQ(joints[j].parent, parents[j]);
  }
  EXPECT_EQ(joints[4].offset, glm::dvec3(0, -45, 0));
  ASSERT_EQ(joints[5].end_sites.size(), 1u);
  EXPECT_EQ(joints[5].end_sites[0], glm::dvec3(0, -5, 12));
  EXPECT_EQ(joints[0].channels,
            (std::vector<ChannelType>{CT::kXposition, CT::kYposition, CT::kZposition,
                                      CT::kZrotation, CT::kXrotation, CT::kYrotation}));
  EXPECT_EQ(raw->first_column, std::vector<uint32_t>{0});
  EXPECT_EQ(raw->channel_count, static_cast<uint32_t>(kTinyChannels));
  EXPECT_EQ(raw->frame_count, 3u);
  EXPECT_DOUBLE_EQ(raw->frame_time, 0.0333333);
  ASSERT_EQ(raw->values.size(), 90u);
  EXPECT_EQ(raw->values[30], 2.0f);    // frame 1 Xposition
  EXPECT_EQ(raw->values[31], 100.0f);  // frame 1 Yposition
  EXPECT_EQ(raw->values[32], 5.0f);
  EXPECT_EQ(raw->values[33], 4.5f);  // (3 * 7 + 3) % 40 - 20 + 0.5
}

TEST(BvhAccept, Tabs) {
  const std::string lf = test::TinyBvh(3);
  ASSERT_PARSES(expected, lf);
  ASSERT_PARSES(raw, ReplaceAll(lf, " ", "\t"));
  ExpectSameBvh(*raw, *expected);
  ASSERT_PARSES(doubled, ReplaceAll(lf, " ", " \t \t"));
  ExpectSameBvh(*doubled, *expected);
}

TEST(BvhAccept, CrLf) {
  const std::string lf = test::TinyBvh(3);
  ASSERT_PARSES(expected, lf);
  ASSERT_PARSES(raw, ReplaceAll(lf, "\n", "\r\n"));
  ExpectSameBvh(*raw, *expected);
}

TEST(BvhAccept, LoneCr) {
  const std::string lf = test::TinyBvh(3);
  ASSERT_PARSES(expected, lf);
  ASSERT_PARSES(raw, ReplaceAll(lf, "\n", "\r"));
  ExpectSameBvh(*raw, *expected);
}

TEST(BvhAccept, MixedLineEndingsAndBlankLines) {
  const std::string lf = test::TinyBvh(4);
  ASSERT_PARSES(expected, lf);
  std::string mixed;
  int line = 0;
  for (char c : lf) {
    if (c != '\n') {
      mixed += c;
      continue;
    }
    const char* endings[] = {"\r\n", "\r", "\n", "\n\r\n", "\r\r"};  // the last two add blank lines
    mixed += endings[line++ % 5];
  }
  ASSERT_PARSES(raw, mixed);
  ExpectSameBvh(*raw, *expected);
}

TEST(BvhAccept, TrailingAndLeadingBlanks) {
  const std::string lf = test::TinyBvh(3);
  ASSERT_PARSES(expected, lf);
  ASSERT_PARSES(trailing, ReplaceAll(lf, "\n", " \t \n"));
  ExpectSameBvh(*trailing, *expected);
  ASSERT_PARSES(leading, "  " + ReplaceAll(lf, "\n", "\n  "));
  ExpectSameBvh(*leading, *expected);
  ASSERT_PARSES(no_final_newline, lf.substr(0, lf.size() - 1));
  ExpectSameBvh(*no_final_newline, *expected);
}

TEST(BvhAccept, Utf8ByteOrderMark) {
  const std::string lf = test::TinyBvh(3);
  ASSERT_PARSES(expected, lf);
  ASSERT_PARSES(raw, "\xEF\xBB\xBF" + lf);
  ExpectSameBvh(*raw, *expected);
}

TEST(BvhAccept, NumberForms) {
  ASSERT_PARSES(raw, OneJoint("6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
                              ".0083333 -0 +1 1e-05 5.1e-06 -.5", ".0083333"));
  ASSERT_EQ(raw->values.size(), 6u);
  EXPECT_EQ(raw->values[0], 0.0083333f);
  EXPECT_EQ(raw->values[1], 0.0f);
  EXPECT_EQ(raw->values[2], 1.0f);
  EXPECT_EQ(raw->values[3], 1e-05f);
  EXPECT_EQ(raw->values[4], 5.1e-06f);
  EXPECT_EQ(raw->values[5], -0.5f);
  EXPECT_DOUBLE_EQ(raw->frame_time, 0.0083333);

  ASSERT_PARSES(more, OneJoint("3 Xposition Yposition Zposition", "1E+2 -12.750 0.000"));
  EXPECT_EQ(more->values, (std::vector<float>{100.0f, -12.75f, 0.0f}));
  // Subnormal values are kept as the nearest float.
  ASSERT_PARSES(tiny, OneJoint("1 Xposition", "1e-40"));
  EXPECT_GT(tiny->values[0], 0.0f);
  EXPECT_NEAR(tiny->values[0], 1e-40f, 1e-44f);

  const std::string offsets =
      "HIERARCHY\nROOT A\n{\nOFFSET +1 -0 1e-05\nCHANNELS 1 Xrotation\nEnd Site\n{\n"
      "OFFSET .5 5.1e-06 -2.5E1\n}\n}\nMOTION\nFrames: 1\nFrame Time: 1e-2\n0\n";
  ASSERT_PARSES(o, offsets);
  EXPECT_EQ(o->skeletons[0].joints[0].offset, glm::dvec3(1.0, 0.0, 1e-05));
  EXPECT_EQ(o->skeletons[0].joints[0].end_sites[0], glm::dvec3(0.5, 5.1e-06, -25.0));
  EXPECT_DOUBLE_EQ(o->frame_time, 0.01);
}

// Motion values of the common form ("[-]digits[.digits]") take a fast path in the reader; every
// float it gives must be the one std::from_chars gives. 60,000 values (fixed seed) of 1 to 12
// digits, 0 to 12 of them after the point, with leading and trailing zeros, "12." and ".5", and
// every power of ten at the fast path's edges (2^24, ten decimals).
TEST(BvhAccept, ShortDecimalsReadAsFromChars) {
  std::mt19937 random(20261221);
  std::vector<std::string> words = {
      "16777216",   "16777217",   "1677721.6", "0.0000000001", "0.00000000001",
      "9999999999", "-0",         "0.",        ".0",           "12.",
      "-.5",        "00012.5000", "8388607.5", "0.1",          "3.14159265"};
  for (int i = 0; i < 60000; ++i) {
    const int digits = 1 + static_cast<int>(random() % 12);
    const int point = static_cast<int>(random() % (digits + 1));
    std::string word = random() % 2 ? "-" : "";
    for (int d = 0; d < digits; ++d) {
      if (d == point) word += '.';
      word += static_cast<char>('0' + random() % 10);
    }
    words.push_back(word);
  }
  while (words.size() % 6 != 0) words.push_back("1");
  // One joint of six channels, a frame per six words.
  std::string frames;
  for (size_t i = 0; i < words.size(); ++i) frames += words[i] + (i % 6 == 5 ? "\n" : " ");
  std::string text = OneJoint("6 Xposition Yposition Zposition Zrotation Xrotation Yrotation", "");
  text = ReplaceAll(text, "Frames: 1", "Frames: " + std::to_string(words.size() / 6));
  const auto raw = ParseBvh(text.substr(0, text.size() - 1) + frames, "decimals.bvh");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  ASSERT_EQ(raw->values.size(), words.size());
  for (size_t i = 0; i < words.size(); ++i) {
    const std::string& word = words[i];
    float expected = 0;
    std::from_chars(word.data(), word.data() + word.size(), expected);
    ASSERT_EQ(std::bit_cast<uint32_t>(raw->values[i]), std::bit_cast<uint32_t>(expected))
        << "'" << word << "': " << raw->values[i] << " against " << expected;
  }
}

TEST(BvhAccept, MotionLabelsWithTabsAndSpaces) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 2 Xposition Zrotation\n"
      "\tEnd Site\n\t{\n\t\tOFFSET 0 1 0\n\t}\n}\nMOTION\nFrames:\t455\nFrame Time:\t0.033333\n";
  for (int f = 0; f < 455; ++f) text += std::to_string(f) + "\t-" + std::to_string(f) + ".25\n";
  ASSERT_PARSES(raw, text);
  EXPECT_EQ(raw->frame_count, 455u);
  EXPECT_DOUBLE_EQ(raw->frame_time, 0.033333);
  ASSERT_EQ(raw->values.size(), 910u);
  EXPECT_EQ(raw->values[908], 454.0f);
  EXPECT_EQ(raw->values[909], -454.25f);

  // "Frames :" and "Frame Time :" with the colon as its own word, and upper case labels.
  ASSERT_PARSES(spaced, ReplaceAll(ReplaceAll(text, "Frames:", "FRAMES :"), "Time:", "TIME :"));
  ExpectSameBvh(*spaced, *raw);
}

TEST(BvhAccept, KeywordsInAnyCase) {
  const std::string lf = test::TinyBvh(2);
  ASSERT_PARSES(expected, lf);
  std::string lower = lf;
  for (const char* keyword :
       {"HIERARCHY", "ROOT", "JOINT", "OFFSET", "CHANNELS", "MOTION", "Frames:", "Frame Time:"}) {
    std::string low = keyword;
    std::transform(low.begin(), low.end(), low.begin(), ::tolower);
    lower = ReplaceAll(lower, keyword, low);
  }
  lower = ReplaceAll(lower, "Zrotation", "zROTATION");
  ASSERT_NE(lower.find("frame time:"), std::string::npos);
  ASSERT_PARSES(raw, ReplaceAll(lower, "End Site", "End site"));
  ExpectSameBvh(*raw, *expected);
  ASSERT_PARSES(lowest, ReplaceAll(lower, "End Site", "end SITE"));
  ExpectSameBvh(*lowest, *expected);
}

TEST(BvhAccept, BraceOnTheNameLine) {
  const std::string lf = test::TinyBvh(2);
  ASSERT_PARSES(expected, lf);
  // "ROOT Hips {", "JOINT Chest {" (tab before the brace) and "JOINT Head{" (none).
  std::string text = ReplaceAll(lf, "ROOT Hips\n{", "ROOT Hips {");
  text = ReplaceAll(text, "JOINT Chest\n\t{", "JOINT Chest\t{");
  text = ReplaceAll(text, "JOINT Head\n\t\t{", "JOINT Head{");
  text = ReplaceAll(text, "JOINT LeftLeg\n\t\t{", "JOINT LeftLeg {");
  ASSERT_EQ(text.find("Hips\n"), std::string::npos);
  ASSERT_PARSES(raw, text);
  ExpectSameBvh(*raw, *expected);
}

TEST(BvhAccept, JointNamesWithSpaces) {
  ASSERT_PARSES(raw,
                "HIERARCHY\nROOT Body Root\n{\nOFFSET 0 0 0\nCHANNELS 1 Xposition\n"
                "JOINT Left Arm  \n{\nOFFSET 1 0 0\nEnd Site\n{\nOFFSET 1 0 0\n}\n}\n"
                "JOINT mixamorig:Hips\n{\nOFFSET 0 1 0\nEnd Site\n{\nOFFSET 1 0 0\n}\n}\n}\n"
                "MOTION\nFrames: 1\nFrame Time: 0.1\n7\n");
  EXPECT_EQ(raw->skeletons[0].joints[0].name, "Body Root");
  EXPECT_EQ(raw->skeletons[0].joints[1].name, "Left Arm");
  EXPECT_EQ(raw->skeletons[0].joints[2].name, "mixamorig:Hips");
  EXPECT_EQ(raw->skeletons[0].joints[2].parent, 0);
}

TEST(BvhAccept, ZeroChannelJoints) {
  ASSERT_PARSES(raw,
                "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n"
                "JOINT Fixed\n{\nOFFSET 0 5 0\nCHANNELS 0\n"
                "JOINT Bare\n{\nOFFSET 0 6 0\n"
                "JOINT Turning\n{\nOFFSET 0 7 0\nCHANNELS 1 Yrotation\n"
                "End Site\n{\nOFFSET 0 1 0\n}\n}\n}\n}\n}\n"
                "MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3 45\n4 5 6 -45\n");
  const auto& joints = raw->skeletons[0].joints;
  ASSERT_EQ(joints.size(), 4u);
  EXPECT_TRUE(joints[1].channels.empty());
  EXPECT_TRUE(joints[2].channels.empty());
  EXPECT_EQ(joints[3].channels, std::vector<ChannelType>{CT::kYrotation});
  EXPECT_EQ(raw->channel_count, 4u);
  EXPECT_EQ(raw->values, (std::vector<float>{1, 2, 3, 45, 4, 5, 6, -45}));
  auto takes = BuildTakes(*raw, "fixed", {0.01});
  ASSERT_TRUE(takes.ok()) << takes.error().message;
  const Skeleton& s = (*takes)[0].skeleton;
  EXPECT_EQ(s.channels(1).count, 0);
  EXPECT_EQ(s.channels(2).first, 3u);
  EXPECT_EQ(s.channels(3).first, 3u);
  EXPECT_EQ(s.ChannelName(3), "Turning.Yrotation");
  EXPECT_EQ((*takes)[0].motion.at(1, 3), -45.0f);
  EXPECT_FLOAT_EQ((*takes)[0].motion.at(1, 2), 0.06f);
}

TEST(BvhAccept, EveryChannelOrder) {
  std::vector<ChannelType> order = {CT::kXposition, CT::kYposition, CT::kZposition,
                                    CT::kXrotation, CT::kYrotation, CT::kZrotation};
  int permutations = 0;
  do {
    std::string channels = "6";
    for (ChannelType type : order) channels += " " + std::string(ChannelTypeName(type));
    ASSERT_PARSES(raw, OneJoint(channels, "10 20 30 40 50 60"));
    ASSERT_EQ(raw->skeletons[0].joints[0].channels, order) << channels;
    // Position columns are scaled on import, whatever their place; rotations are not.
    auto takes = BuildTakes(*raw, "order", {0.5});
    ASSERT_TRUE(takes.ok()) << takes.error().message;
    for (uint32_t c = 0; c < 6; ++c) {
      const float value = 10.0f * static_cast<float>(c + 1);
      EXPECT_EQ((*takes)[0].motion.at(0, c), IsPosition(order[c]) ? value * 0.5f : value)
          << channels;
    }
    ++permutations;
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(permutations, 720);
}

TEST(BvhAccept, InterleavedPositionsAndRotations) {
  ASSERT_PARSES(raw, OneJoint("6 Zrotation Xposition Xrotation Yposition Yrotation Zposition",
                              "90 100 -30 200 15 300"));
  EXPECT_EQ(raw->skeletons[0].joints[0].channels,
            (std::vector<ChannelType>{CT::kZrotation, CT::kXposition, CT::kXrotation,
                                      CT::kYposition, CT::kYrotation, CT::kZposition}));
  auto takes = BuildTakes(*raw, "interleaved", {0.01});
  ASSERT_TRUE(takes.ok());
  const Take& take = (*takes)[0];
  const JointChannels& c = take.skeleton.channels(0);
  EXPECT_EQ(c.position[0], 1);
  EXPECT_EQ(c.position[1], 3);
  EXPECT_EQ(c.position[2], 5);
  EXPECT_EQ(c.rotation_count, 3);
  EXPECT_EQ(c.rotation_axis[0], 2);
  EXPECT_EQ(c.rotation_column[2], 4);
  EXPECT_FLOAT_EQ(take.motion.at(0, 1), 1.0f);
  EXPECT_FLOAT_EQ(take.motion.at(0, 3), 2.0f);
  EXPECT_FLOAT_EQ(take.motion.at(0, 5), 3.0f);
  EXPECT_EQ(take.motion.at(0, 0), 90.0f);
  EXPECT_EQ(take.motion.at(0, 4), 15.0f);
  EXPECT_FLOAT_EQ(take.skeleton.offset(0).z, 0.03f);
}

TEST(BvhAccept, SeveralRoots) {
  const std::string text =
      "HIERARCHY\n"
      "ROOT Root1\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\n"
      "\tJOINT Spine\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n\t}\n}\n"
      "ROOT Root2\n{\n\tOFFSET 100 0 0\n\tCHANNELS 3 Xposition Yposition Zposition\n"
      "\tJOINT Spine\n\t{\n\t\tOFFSET 0 20 0\n\t\tCHANNELS 1 Yrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n\t}\n}\n"
      "ROOT Prop\n{\n\tOFFSET 0 0 50\n\tCHANNELS 0\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.1\n"
      "1 2 3 4 5 6 7 8 9 10 20 30 40\n"
      "-1 -2 -3 -4 -5 -6 -7 -8 -9 -10 -20 -30 -40\n";
  ASSERT_PARSES(raw, text);
  ASSERT_EQ(raw->skeletons.size(), 3u);
  EXPECT_EQ(raw->first_column, (std::vector<uint32_t>{0, 9, 13}));
  EXPECT_EQ(raw->channel_count, 13u);
  EXPECT_EQ(raw->skeletons[1].joints[0].name, "Root2");
  EXPECT_EQ(raw->skeletons[1].joints[1].name, "Spine");  // names are per skeleton
  EXPECT_EQ(raw->skeletons[1].joints[1].parent, 0);
  EXPECT_EQ(raw->skeletons[2].joints.size(), 1u);

  auto takes = BuildTakes(*raw, "stem", {0.01});
  ASSERT_TRUE(takes.ok()) << takes.error().message;
  ASSERT_EQ(takes->size(), 3u);
  const std::vector<std::string> names = {"stem#Root1", "stem#Root2", "stem#Prop"};
  const std::vector<uint32_t> channels = {9, 4, 0};
  for (uint32_t i = 0; i < 3; ++i) {
    const Take& take = (*takes)[i];
    EXPECT_EQ(take.name, names[i]);
    EXPECT_EQ(take.root_name, names[i].substr(5));
    EXPECT_EQ(take.source_root, i);
    EXPECT_EQ(take.motion.channel_count(), channels[i]);
    EXPECT_EQ(take.motion.frame_count(), 2u);
    EXPECT_DOUBLE_EQ(take.motion.frame_time(), 0.1);
  }
  const Motion& m1 = (*takes)[0].motion;
  EXPECT_FLOAT_EQ(m1.at(0, 0), 0.01f);
  EXPECT_EQ(m1.at(0, 8), 9.0f);
  EXPECT_EQ(m1.at(1, 3), -4.0f);
  const Motion& m2 = (*takes)[1].motion;
  EXPECT_FLOAT_EQ(m2.at(0, 0), 0.10f);
  EXPECT_FLOAT_EQ(m2.at(1, 2), -0.30f);
  EXPECT_EQ(m2.at(0, 3), 40.0f);
  EXPECT_EQ(m2.at(1, 3), -40.0f);
  EXPECT_FLOAT_EQ((*takes)[1].skeleton.offset(0).x, 1.0f);
  EXPECT_FLOAT_EQ((*takes)[2].skeleton.offset(0).z, 0.5f);
}

TEST(BvhAccept, SingleRootTakeIsNamedAfterTheStem) {
  ASSERT_PARSES(raw, test::TinyBvh(2));
  auto takes = BuildTakes(*raw, "walk");
  ASSERT_TRUE(takes.ok());
  ASSERT_EQ(takes->size(), 1u);
  EXPECT_EQ((*takes)[0].name, "walk");
  EXPECT_EQ((*takes)[0].root_name, "Hips");
  EXPECT_EQ((*takes)[0].units.unit, "cm");
  EXPECT_FLOAT_EQ((*takes)[0].motion.at(1, 1), 1.0f);  // 100 cm
}

TEST(BvhAccept, TenThousandDeepHierarchy) {
  ASSERT_PARSES(raw, DeepChainBvh(10000));
  const auto& joints = raw->skeletons[0].joints;
  ASSERT_EQ(joints.size(), 10000u);
  EXPECT_EQ(joints[9999].name, "J9999");
  EXPECT_EQ(joints[9999].parent, 9998);
  EXPECT_EQ(joints[5000].parent, 4999);
  ASSERT_EQ(joints[9999].end_sites.size(), 1u);
  EXPECT_EQ(raw->channel_count, 10000u);
  auto takes = BuildTakes(*raw, "deep", {0.01});
  ASSERT_TRUE(takes.ok()) << takes.error().message;
  EXPECT_EQ((*takes)[0].skeleton.joint_count(), 10000u);
}

}  // namespace
}  // namespace mogra::parser_test
