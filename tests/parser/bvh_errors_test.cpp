// Bad BVH input: every case fails at an exact line:column with a message that says what was
// expected and what was found, and importing the same file writes nothing to the database.
//
// Line numbers refer to the small file of bvh_test_util.h (SmallLines): 1 HIERARCHY, 2 ROOT
// Hips, 6 JOINT Chest, 9 Chest's CHANNELS, 10 End Site, 16 MOTION, 17 Frames, 18 Frame Time,
// 19-20 the two frame lines.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "tests/parser/bvh_test_util.h"

namespace mogra::parser_test {
namespace {

std::string Small(int first, int last) {
  return SmallLines(first, last);
}

// SmallBvh with line `number` replaced by `text`.
std::string SmallWithLine(int number, const std::string& text) {
  return Small(1, number - 1) + text + "\n" + (number < 20 ? Small(number + 1, 20) : "");
}

// ---- empty, truncated ---------------------------------------------------------------------------

TEST(BvhReject, EmptyFile) {
  ExpectRejected("", 1, 1, {"empty file: expected HIERARCHY"});
}

TEST(BvhReject, WhitespaceOnly) {
  ExpectRejected(" \n\t\n", 3, 1, {"expected HIERARCHY, found end of file"});
}

TEST(BvhReject, NotAHierarchy) {
  ExpectRejected("HIERARCH\nROOT Hips\n", 1, 1, {"expected HIERARCHY, found 'HIERARCH'"});
}

TEST(BvhReject, TruncatedInEndSite) {
  ExpectRejected(Small(1, 11), 12, 1,
                 {"unexpected end of file: expected '}' to close End Site opened at line 10"});
}

TEST(BvhReject, TruncatedInJoint) {
  ExpectRejected(Small(1, 9), 10, 1,
                 {"unexpected end of file: expected '}' to close joint 'Chest' opened at line 6"});
}

TEST(BvhReject, TruncatedMidOffset) {
  ExpectRejected(Small(1, 11) + "\t\t\tOFFSET 0 5", 12, 14,
                 {"expected an OFFSET value, found end of file"});
}

TEST(BvhReject, TruncatedAfterMotionKeyword) {
  ExpectRejected(Small(1, 16), 17, 1, {"expected 'Frames:', found end of file"});
}

TEST(BvhReject, TruncatedMidFramesLabel) {
  ExpectRejected(Small(1, 16) + "Fram", 17, 1, {"expected 'Frames:', found 'Fram'"});
}

TEST(BvhReject, TruncatedBeforeFrameTime) {
  ExpectRejected(Small(1, 17), 18, 1, {"expected 'Frame Time:', found end of file"});
}

TEST(BvhReject, TruncatedBeforeFirstFrame) {
  ExpectRejected(Small(1, 18), 19, 1,
                 {"unexpected end of file", "'Frames: 2' (line 17)", "only 0 frame line(s) found"});
}

TEST(BvhReject, TruncatedMidFrame) {
  ExpectRejected(Small(1, 19) + "9 8 7 6", 20, 8,
                 {"frame 2 has 4 values, expected 9 (one per channel)"});
}

// ---- frame lines --------------------------------------------------------------------------------

TEST(BvhReject, FewerValuesOnFrameLine) {
  ExpectRejected(SmallWithLine(20, "9 8 7 6 5 4 3 2"), 20, 16,
                 {"frame 2 has 8 values, expected 9 (one per channel)"});
}

TEST(BvhReject, MoreValuesOnFrameLine) {
  ExpectRejected(SmallWithLine(20, "9 8 7 6 5 4 3 2 1 0"), 20, 19,
                 {"frame 2 has 10 values, expected 9 (one per channel)"});
  ExpectRejected(SmallWithLine(19, "1 2 3 4 5 6 7 8 9 10 11 12"), 19, 19,
                 {"frame 1 has 12 values, expected 9"});
}

TEST(BvhReject, FewerFrameLinesThanFrames) {
  ExpectRejected(SmallWithLine(17, "Frames: 3"), 21, 1,
                 {"unexpected end of file", "'Frames: 3' (line 17)", "only 2 frame line(s) found"});
}

TEST(BvhReject, MoreFrameLinesThanFrames) {
  ExpectRejected(SmallWithLine(17, "Frames: 1"), 20, 1,
                 {"frame count mismatch: 'Frames: 1' (line 17)",
                  "1 more non-empty line(s) follow the last frame"});
  ExpectRejected(SmallWithLine(17, "Frames: 1") + "\n\n1 1 1 1 1 1 1 1 1\n", 20, 1,
                 {"frame count mismatch", "2 more non-empty line(s)"});
}

TEST(BvhReject, ErrorLocationsWithOtherLineEndings) {
  const std::string lf = SmallWithLine(20, "9 8 7 6 5 4 3 2");
  std::string crlf, cr, mixed;
  int line = 0;
  for (char c : lf) {
    if (c != '\n') {
      crlf += c, cr += c, mixed += c;
      continue;
    }
    crlf += "\r\n";
    cr += '\r';
    const int kind = line++ % 3;
    mixed += kind == 0 ? "\r\n" : kind == 1 ? "\r" : "\n";
  }
  for (const std::string& text : {crlf, cr, mixed}) {
    ExpectRejected(text, 20, 16, {"frame 2 has 8 values, expected 9"});
  }
}

// ---- values -------------------------------------------------------------------------------------

TEST(BvhReject, NanValue) {
  ExpectRejected(SmallWithLine(19, "1 2 nan 4 5 6 7 8 9"), 19, 5,
                 {"expected a finite number (NaN and infinity are not motion), found 'nan'"});
  ExpectRejected(SmallWithLine(19, "1 2 -NaN 4 5 6 7 8 9"), 19, 5,
                 {"expected a finite number", "found '-NaN'"});
}

TEST(BvhReject, InfValue) {
  ExpectRejected(SmallWithLine(20, "9 8 7 inf 5 4 3 2 1"), 20, 7,
                 {"expected a finite number (NaN and infinity are not motion), found 'inf'"});
  ExpectRejected(SmallWithLine(20, "9 8 7 -infinity 5 4 3 2 1"), 20, 7,
                 {"expected a finite number", "found '-infinity'"});
}

TEST(BvhReject, WindowsIndeterminateValue) {
  ExpectRejected(SmallWithLine(20, "1.#IND 8 7 6 5 4 3 2 1"), 20, 1,
                 {"expected a number, found '1.#IND'"});
  ExpectRejected(SmallWithLine(20, "9 8 -1.#INF 6 5 4 3 2 1"), 20, 5,
                 {"expected a number, found '-1.#INF'"});
  ExpectRejected(SmallWithLine(20, "9 8 7 6 5 4 3 2 1.#QNAN"), 20, 17,
                 {"expected a number, found '1.#QNAN'"});
}

TEST(BvhReject, ValueOutOfFloatRange) {
  ExpectRejected(SmallWithLine(19, "1e39 2 3 4 5 6 7 8 9"), 19, 1,
                 {"value out of range for a 32-bit float, found '1e39'"});
}

// Bug: a value beyond double range ("1e999") is read as 0 instead of being rejected.
TEST(BvhReject, ValueOutOfDoubleRange) {
  ExpectRejected(SmallWithLine(19, "1e999 2 3 4 5 6 7 8 9"), 19, 1,
                 {"out of range", "found '1e999'"});
  ExpectRejected(SmallWithLine(19, "1 2 3 4 5 6 7 8 -1e999"), 19, 17,
                 {"out of range", "found '-1e999'"});
}

// Bug: "+-1" (two signs) is read as -1.
TEST(BvhReject, TwoSigns) {
  ExpectRejected(SmallWithLine(19, "+-1 2 3 4 5 6 7 8 9"), 19, 1,
                 {"expected a number, found '+-1'"});
  ExpectRejected(SmallWithLine(19, "++1 2 3 4 5 6 7 8 9"), 19, 1,
                 {"expected a number, found '++1'"});
}

TEST(BvhReject, BadOffsetValues) {
  ExpectRejected(SmallWithLine(8, "\t\tOFFSET 0 nan 0"), 8, 12,
                 {"an OFFSET value must be a finite number, found 'nan'"});
  ExpectRejected(SmallWithLine(8, "\t\tOFFSET 0 1e999 0"), 8, 12,
                 {"an OFFSET value must be a finite number, found '1e999'"});
  ExpectRejected(SmallWithLine(8, "\t\tOFFSET 0 ten 0"), 8, 12,
                 {"expected an OFFSET value, found 'ten'"});
  ExpectRejected(SmallWithLine(8, "\t\tOFFSET 0 10"), 9, 3,
                 {"expected an OFFSET value, found 'CHANNELS'"});
}

// ---- hierarchy keywords and braces --------------------------------------------------------------

TEST(BvhReject, UnknownKeywordInJoint) {
  ExpectRejected(SmallWithLine(9, "\t\tROTATION 3 Zrotation Xrotation Yrotation"), 9, 3,
                 {"expected OFFSET, CHANNELS, JOINT, End Site or '}', found 'ROTATION'"});
}

TEST(BvhReject, UnknownKeywordInEndSite) {
  ExpectRejected(SmallWithLine(12, "\t\t\tPOSITION 0 5 0"), 12, 4,
                 {"expected OFFSET or '}', found 'POSITION'"});
}

TEST(BvhReject, UnknownKeywordAtTopLevel) {
  ExpectRejected("HIERARCHY\nSKELETON Hips\n{\n}\n", 2, 1, {"expected ROOT, found 'SKELETON'"});
  ExpectRejected(Small(1, 15) + "CLIP\n", 16, 1, {"expected ROOT or MOTION, found 'CLIP'"});
}

TEST(BvhReject, EndWithoutSite) {
  ExpectRejected(SmallWithLine(10, "\t\tEnd Effector"), 10, 7,
                 {"expected 'Site' after 'End', found 'Effector'"});
}

TEST(BvhReject, MissingCloseBraceAtEof) {
  ExpectRejected(Small(1, 14), 15, 1,
                 {"unexpected end of file: expected '}' to close joint 'Hips' opened at line 2"});
}

TEST(BvhReject, ExtraCloseBrace) {
  ExpectRejected(Small(1, 15) + "}\n" + Small(16, 20), 16, 1,
                 {"expected ROOT or MOTION, found '}'"});
}

TEST(BvhReject, MotionWhileJointOpen) {
  ExpectRejected(Small(1, 14) + Small(16, 20), 15, 1,
                 {"expected '}' to close joint 'Hips' opened at line 2, found 'MOTION' "
                  "(unbalanced braces)"});
}

TEST(BvhReject, RootWhileJointOpen) {
  ExpectRejected(Small(1, 8) + "ROOT Other\n{\n", 9, 1,
                 {"expected '}' to close joint 'Chest' opened at line 6, found 'ROOT' "
                  "(unbalanced braces)"});
}

// Bug: the message names the joint that owns the End Site but gives the End Site's line.
TEST(BvhReject, MotionWhileEndSiteOpen) {
  ExpectRejected(Small(1, 12) + Small(16, 20), 13, 1,
                 {"expected '}' to close End Site opened at line 10, found 'MOTION'"});
}

TEST(BvhReject, CloseBraceBeforeOffset) {
  ExpectRejected(Small(1, 11) + Small(13, 20), 12, 3,
                 {"expected OFFSET before '}' closing the block opened at line 10"});
}

TEST(BvhReject, EndSiteContents) {
  ExpectRejected(SmallWithLine(12, "\t\t\tCHANNELS 1 Xrotation"), 12, 4,
                 {"an End Site cannot have CHANNELS"});
  ExpectRejected(SmallWithLine(12, "\t\t\tJOINT Finger"), 12, 4,
                 {"an End Site cannot have child joints"});
  ExpectRejected(SmallWithLine(12, "\t\t\tEnd Site"), 12, 4,
                 {"an End Site cannot contain another End Site"});
}

TEST(BvhReject, SecondOffsetOrChannels) {
  ExpectRejected(SmallWithLine(9, "\t\tOFFSET 1 1 1"), 9, 3, {"second OFFSET in the same block"});
  ExpectRejected(SmallWithLine(10, "\t\tCHANNELS 1 Xrotation\n\t\tEnd Site"), 10, 3,
                 {"second CHANNELS in the same joint"});
}

TEST(BvhReject, DuplicateJointName) {
  ExpectRejected(SmallWithLine(6, "\tJOINT Hips"), 6, 8,
                 {"duplicate joint name 'Hips' (first defined at line 2)"});
}

// Bug: a missing name is reported as "found end of file" although the file goes on.
TEST(BvhReject, RootWithoutName) {
  ExpectRejected("HIERARCHY\nROOT\n{\n" + Small(4, 20), 2, 5,
                 {"expected a joint name, found end of line"});
}

TEST(BvhReject, MissingMotion) {
  ExpectRejected(Small(1, 15), 16, 1, {"expected ROOT or MOTION, found end of file"});
}

TEST(BvhReject, MotionWithoutRoot) {
  ExpectRejected("HIERARCHY\nMOTION\nFrames: 1\n", 2, 1, {"expected ROOT, found 'MOTION'"});
}

TEST(BvhReject, NoChannelsAnywhere) {
  ExpectRejected(Small(1, 4) + Small(6, 8) + Small(10, 20), 14, 1,
                 {"the hierarchy declares no CHANNELS: there is nothing to animate"});
}

// ---- motion header ------------------------------------------------------------------------------

TEST(BvhReject, ZeroFrameTime) {
  ExpectRejected(SmallWithLine(18, "Frame Time: 0"), 18, 13,
                 {"expected a positive frame time in seconds, found '0'"});
  ExpectRejected(SmallWithLine(18, "Frame Time: -0"), 18, 13,
                 {"expected a positive frame time in seconds, found '-0'"});
}

TEST(BvhReject, NegativeFrameTime) {
  ExpectRejected(SmallWithLine(18, "Frame Time: -0.04"), 18, 13,
                 {"expected a positive frame time in seconds, found '-0.04'"});
}

TEST(BvhReject, FrameTimeNotANumber) {
  ExpectRejected(SmallWithLine(18, "Frame Time: fast"), 18, 13,
                 {"expected a frame time in seconds, found 'fast'"});
  ExpectRejected(SmallWithLine(18, "Frame Time: nan"), 18, 13,
                 {"a frame time in seconds must be a finite number, found 'nan'"});
}

TEST(BvhReject, TextAfterFrameTime) {
  ExpectRejected(SmallWithLine(18, "Frame Time: 0.04 s"), 18, 18,
                 {"expected end of line after the frame time, found 's'"});
}

TEST(BvhReject, ZeroFrames) {
  ExpectRejected(SmallWithLine(17, "Frames: 0"), 17, 9,
                 {"expected at least one frame, found 'Frames: 0'"});
}

TEST(BvhReject, NegativeFrames) {
  ExpectRejected(SmallWithLine(17, "Frames: -2"), 17, 9, {"expected a frame count, found '-2'"});
}

// ---- channels -----------------------------------------------------------------------------------

TEST(BvhReject, SevenChannels) {
  ExpectRejected(SmallWithLine(9,
                               "\t\tCHANNELS 7 Zrotation Xrotation Yrotation Xposition Yposition "
                               "Zposition Xrotation"),
                 9, 12, {"expected a channel count (0 to 6), found '7'"});
}

TEST(BvhReject, ChannelCountNotANumber) {
  ExpectRejected(SmallWithLine(9, "\t\tCHANNELS three Zrotation Xrotation Yrotation"), 9, 12,
                 {"expected a channel count (0 to 6), found 'three'"});
}

TEST(BvhReject, UnknownChannelName) {
  ExpectRejected(SmallWithLine(9, "\t\tCHANNELS 3 Zrotation Wrotation Yrotation"), 9, 24,
                 {"expected a channel name (Xposition, Yposition, Zposition, Xrotation, "
                  "Yrotation, Zrotation; 3 declared, 1 given), found 'Wrotation'"});
}

TEST(BvhReject, FewerChannelNamesThanDeclared) {
  ExpectRejected(SmallWithLine(9, "\t\tCHANNELS 3 Zrotation Xrotation"), 10, 3,
                 {"expected a channel name", "3 declared, 2 given", "found 'End'"});
}

TEST(BvhReject, RepeatedChannel) {
  ExpectRejected(SmallWithLine(9, "\t\tCHANNELS 3 Zrotation Xrotation Zrotation"), 9, 34,
                 {"channel 'Zrotation' repeated in joint 'Chest'"});
}

// ---- not text -----------------------------------------------------------------------------------

TEST(BvhReject, BinaryGarbageWithNuls) {
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> high(0x80, 0xff);
  // Three lines of high bytes (no newline, NUL or BOM); the first NUL is on line 3, column 5.
  std::string garbage = "\x89";
  for (int line = 0; line < 3; ++line) {
    for (int i = 0; i < (line == 2 ? 4 : 20); ++i) garbage += static_cast<char>(high(rng));
    if (line < 2) garbage += line == 0 ? "\r\n" : "\n";
  }
  garbage += std::string("\0\0\x01", 3);
  for (int i = 0; i < 100; ++i) garbage += static_cast<char>(rng() & 0xff);
  ExpectRejected(garbage, 3, 5, {"NUL byte: this is a binary file, not BVH text"});
}

TEST(BvhReject, RandomBytes) {
  std::mt19937 rng(42);
  std::string bytes = "\x01";  // not a byte-order mark
  for (int i = 0; i < 4096; ++i) bytes += static_cast<char>(rng() & 0xff);
  // The expected location of the first NUL, counting lines as the reader documents.
  const size_t nul = bytes.find('\0');
  ASSERT_NE(nul, std::string::npos);
  const auto lines = SplitLines(std::string_view(bytes).substr(0, nul));
  ExpectRejected(bytes, static_cast<int>(lines.size()), static_cast<int>(lines.back().size()) + 1,
                 {"NUL byte"});
}

TEST(BvhReject, ElfHeader) {
  std::string elf(
      "\x7f"
      "ELF\x02\x01\x01\x00\x00\x00\x00\x00\x00\x00\x00\x00\x02\x00\x3e\x00",
      20);
  elf += std::string(200, '\0');
  ExpectRejected(elf, 1, 8, {"NUL byte: this is a binary file, not BVH text"});
}

// The example of docs/bvh-import.md: the first bytes of an ELF file, without a NUL.
TEST(BvhReject, ElfMagicOnly) {
  ExpectRejected(
      "\x7f"
      "ELF\x02\x01\x01",
      1, 1, {"expected HIERARCHY, found '\\x7fELF\\x02\\x01\\x01'"});
}

TEST(BvhReject, PngHeader) {
  const std::string png("\x89PNG\r\n\x1a\n\x00\x00\x00\x0dIHDR", 16);
  ExpectRejected(png, 3, 1, {"NUL byte"});
}

TEST(BvhReject, PrintableGarbage) {
  ExpectRejected("\x7f\x45LF-ish text\n", 1, 1, {"expected HIERARCHY, found '\\x7fELF-ish'"});
}

TEST(BvhReject, Utf16LittleEndian) {
  std::string text = "\xFF\xFE";
  for (char c : SmallBvh()) text += std::string{c, '\0'};
  ExpectRejected(text, 1, 1, {"UTF-16 text is not supported: save the file as UTF-8 or ASCII"});
}

TEST(BvhReject, Utf16BigEndian) {
  std::string text = "\xFE\xFF";
  for (char c : SmallBvh()) text += std::string{'\0', c};
  ExpectRejected(text, 1, 1, {"UTF-16 text is not supported"});
}

// ---- deep hierarchies ---------------------------------------------------------------------------

TEST(BvhReject, TenThousandDeepTruncated) {
  const std::string full = DeepChainBvh(10000);
  const auto lines = SplitLines(full);
  // Line 2 + 4j opens joint j; the End Site opens on line 40002, its OFFSET is line 40004.
  ASSERT_EQ(lines[40001], "End Site\n");
  std::string cut;
  for (size_t i = 0; i < 40004; ++i) cut += lines[i];
  ExpectRejected(cut, 40005, 1,
                 {"unexpected end of file: expected '}' to close End Site opened at line 40002"});
  cut.clear();
  for (size_t i = 0; i < 2 + 4 * 5001 - 1; ++i) cut += lines[i];  // through J5000's CHANNELS
  ExpectRejected(cut, 20006, 1, {"expected '}' to close joint 'J5000' opened at line 20002"});
}

}  // namespace
}  // namespace mogra::parser_test
