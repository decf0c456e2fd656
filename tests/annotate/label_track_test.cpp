#include "annotate/label_track.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace mogra {
namespace {

constexpr double k30Fps = 1.0 / 30;

// A small library: names with a comma and quotes, a name shared by two takes, a CMU-style name.
const std::vector<TakeInfo> kTakes = {
    {1, "walk_01", 120, k30Fps}, {2, "run_02", 60, k30Fps}, {3, "jump, \"high\"", 100, 0.04},
    {4, "dup", 10, k30Fps},      {5, "dup", 10, k30Fps},    {12, "141_05", 115, k30Fps},
};

Result<std::vector<LabelRow>> Parse(const std::string& text, LabelFormat format,
                                    const std::string& file,
                                    const LabelTrackOptions& options = {}) {
  return ParseLabelTrack(text, file, format, kTakes, options);
}
Result<std::vector<LabelRow>> Csv(const std::string& text, const LabelTrackOptions& options = {}) {
  return Parse(text, LabelFormat::kCsv, "labels.csv", options);
}
Result<std::vector<LabelRow>> Json(const std::string& text, const LabelTrackOptions& options = {}) {
  return Parse(text, LabelFormat::kJson, "labels.json", options);
}
Result<std::vector<LabelRow>> Babel(const std::string& text,
                                    const LabelTrackOptions& options = {}) {
  return Parse(text, LabelFormat::kBabel, "babel.json", options);
}

std::string ErrorOf(const Result<std::vector<LabelRow>>& result) {
  return result.ok() ? std::string("(no error)") : result.error().message;
}

// The error holds exactly one problem, at `where` ("file:line:column: "), mentioning `keyword`.
void ExpectOneProblem(const Result<std::vector<LabelRow>>& result, const std::string& where,
                      const std::string& keyword) {
  ASSERT_FALSE(result.ok()) << "no row may be applied when a row is bad";
  const std::string& message = result.error().message;
  EXPECT_EQ(message.rfind(where, 0), 0u) << message;
  EXPECT_NE(message.find(keyword), std::string::npos) << message;
  EXPECT_NE(message.find("1 problem(s) in 1 row(s); no row was applied"), std::string::npos)
      << message;
}

LabelRow Row(int64_t take, uint32_t first, uint32_t end, std::string symbol,
             std::map<std::string, std::string> extras = {}) {
  LabelRow row;
  row.take_id = take;
  row.first = first;
  row.end = end;
  row.symbol = std::move(symbol);
  row.extras = std::move(extras);
  return row;
}

void ExpectSameLabels(const std::vector<LabelRow>& got, const std::vector<LabelRow>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_TRUE(got[i].SameLabel(want[i]))
        << "row " << i << ": got take " << got[i].take_id << " [" << got[i].first << ", "
        << got[i].end << ") " << got[i].symbol << ", want take " << want[i].take_id << " ["
        << want[i].first << ", " << want[i].end << ") " << want[i].symbol;
  }
}

// ---- CSV -----------------------------------------------------------------------------------

TEST(LabelTrackCsv, ReadsASpreadsheetExport) {
  const std::string text =
      "\xEF\xBB\xBF# session 4, labelled by ana\r\n"
      "Symbol, performer ,take,first,end,note,\r\n"
      "\r\n"
      "walk,ana,walk_01,0,40,,\r\n"
      "  # a comment between rows\r\n"
      "\"pass,high\",bo,take:2,10,20,\"said \"\"ok\"\"\r\nthen left\",\r\n"
      "run , ana , 2 , 20 , 60 ,,\r\n"
      "jump,,\"jump, \"\"high\"\"\",0,100\r\n";
  const auto rows = Csv(text);
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  ExpectSameLabels(*rows, {Row(1, 0, 40, "walk", {{"performer", "ana"}}),
                           Row(2, 10, 20, "pass,high",
                               {{"performer", "bo"}, {"note", "said \"ok\"\r\nthen left"}}),
                           Row(2, 20, 60, "run", {{"performer", "ana"}}), Row(3, 0, 100, "jump")});
  EXPECT_EQ((*rows)[0].line, 4u);
  EXPECT_EQ((*rows)[1].line, 6u);
  EXPECT_EQ((*rows)[2].line, 8u);  // the quoted line break counts as a line
  EXPECT_EQ((*rows)[3].line, 9u);
}

TEST(LabelTrackCsv, AcceptsLfLoneCrAndWholeNumbersWrittenAsDecimals) {
  const auto rows = Csv("take,first,end,symbol\rwalk_01,0,40.0,a\nwalk_01,4e1,50,b");
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  ExpectSameLabels(*rows, {Row(1, 0, 40, "a"), Row(1, 40, 50, "b")});
  EXPECT_EQ((*rows)[1].line, 3u);
}

TEST(LabelTrackCsv, EmptyTrackHasNoRows) {
  const auto rows = Csv("take,first,end,symbol\n\n# nothing yet\n");
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  EXPECT_TRUE(rows->empty());
}

TEST(LabelTrackCsv, HeaderErrorsAreLocated) {
  auto r = Csv("# header missing\n\nwalk_01,0,40,walk\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message,
            "labels.csv:3:1: expected a header row naming the columns take, first, end, symbol; "
            "found no 'take' column");
  r = Csv("");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("labels.csv:1:1: expected a header row", 0), 0u);
  r = Csv("take,first,end,symbol,FIRST\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "labels.csv:1:23: duplicate column 'FIRST'");
}

TEST(LabelTrackCsv, QuotingErrorsAreLocated) {
  auto r = Csv("take,first,end,symbol\nwalk_01,0,40,\"walk\n\nwalk_01,40,50,x\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message,
            "labels.csv:2:14: expected '\"' to close the quoted field, found end of file");
  r = Csv("take,first,end,symbol\nwalk_01,0,40,\"walk\"x\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message,
            "labels.csv:2:20: expected ',' or end of line after a quoted field, found 'x'");
}

TEST(LabelTrackCsv, FieldCountMustMatchTheHeader) {
  ExpectOneProblem(Csv("take,first,end,symbol\nwalk_01,0,40\n"),
                   "labels.csv:2:1: ", "expected 4 fields as in the header, found 3");
  ExpectOneProblem(Csv("take,first,end,symbol\nwalk_01,0,40,walk,oops\n"),
                   "labels.csv:2:19: ", "expected 4 fields as in the header, found 5");
  EXPECT_TRUE(Csv("take,first,end,symbol\nwalk_01,0,40,walk,,\n").ok());  // padded cells
}

// ---- bad rows, one at a time, with their exact location --------------------------------------

struct BadRowCase {
  const char* row;  // the second line of a CSV file
  const char* where;
  const char* keyword;
};

TEST(LabelTrackValidation, EachBadRowIsLocated) {
  const BadRowCase cases[] = {
      {"walk_02,0,40,walk", "labels.csv:2:1: ", "unknown take 'walk_02'"},
      {"take:99,0,40,walk", "labels.csv:2:1: ", "no take has id 99"},
      {"99,0,40,walk", "labels.csv:2:1: ", "no take has id 99"},
      {"99999999999999999999,0,40,walk", "labels.csv:2:1: ", "no take has id 99999999999999999999"},
      {"take:x,0,40,walk", "labels.csv:2:1: ", "expected a take id after 'take:'"},
      {",0,40,walk", "labels.csv:2:1: ", "expected a take (an id or a name), found an empty"},
      {"dup,0,5,walk", "labels.csv:2:1: ", "take name 'dup' is ambiguous (take:4, take:5"},
      {"walk_01, 40,40,walk", "labels.csv:2:10: ", "expected first < end, found first 40, end 40"},
      {"walk_01,50,40,walk", "labels.csv:2:9: ", "an empty range"},
      {"walk_01,0,121,walk", "labels.csv:2:11: ",
       "expected end <= 120 (the frames of take 'walk_01' (take:1)), found 121"},
      {"walk_01,-3,40,walk", "labels.csv:2:9: ", "found '-3': frames cannot be negative"},
      {"walk_01,0,40.5,walk",
       "labels.csv:2:11: ", "expected a whole frame number for 'end', found '40.5'"},
      {"walk_01,ten,40,walk",
       "labels.csv:2:9: ", "expected a frame number for 'first', found 'ten'"},
      {"walk_01,,40,walk", "labels.csv:2:9: ", "expected a frame number for 'first', found ''"},
      {"walk_01,0,4294967296,walk", "labels.csv:2:11: ", "(too large)"},
      {"walk_01,0,40,", "labels.csv:2:14: ", "expected a symbol, found an empty one"},
      {"walk_01,0,40,\"walk left\"",
       "labels.csv:2:14: ", "expected a symbol without white space, found 'walk left'"},
  };
  for (const BadRowCase& c : cases) {
    SCOPED_TRACE(c.row);
    ExpectOneProblem(Csv(std::string("take,first,end,symbol\n") + c.row + "\n"), c.where,
                     c.keyword);
  }
}

TEST(LabelTrackValidation, DuplicatesNameTheFirstRow) {
  const std::string text =
      "take,first,end,symbol\nwalk_01,0,40,walk\nrun_02,0,5,run\n"
      "take:1,0,40,walk\n";
  ExpectOneProblem(Csv(text),
                   "labels.csv:4:1: ", "duplicate row: the same take, frames and symbol as line 2");
  LabelTrackOptions overlaps;
  overlaps.allow_overlaps = true;  // duplicates stay errors
  EXPECT_FALSE(Csv(text, overlaps).ok());
}

TEST(LabelTrackValidation, OverlapsNameBothLines) {
  const std::string text =
      "take,first,end,symbol\nwalk_01,30,60,turn\nwalk_01,0,40,walk\nrun_02,0,60,run\n"
      "walk_01,60,120,walk\n";
  ExpectOneProblem(Csv(text), "labels.csv:3:1: ",
                   "rows at lines 2 and 3 overlap on take 'walk_01' (take:1): frames [30, 60) and "
                   "[0, 40)");
  LabelTrackOptions overlaps;
  overlaps.allow_overlaps = true;
  const auto rows = Csv(text, overlaps);
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  EXPECT_EQ(rows->size(), 4u);
}

TEST(LabelTrackValidation, AContainedRowOverlapsTheRowReachingFurthest) {
  // [0,100) contains [10,20) and [30,40): both overlap line 2, though not each other.
  const auto r = Csv("take,first,end,symbol\nwalk_01,0,100,a\nwalk_01,10,20,b\nwalk_01,30,40,c\n");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("labels.csv:3:1: rows at lines 2 and 3 overlap"),
            std::string::npos);
  EXPECT_NE(r.error().message.find("labels.csv:4:1: rows at lines 2 and 4 overlap"),
            std::string::npos);
}

TEST(LabelTrackValidation, EveryBadRowIsListedAndNoRowIsApplied) {
  const std::string text =
      "take,first,end,symbol\n"
      "walk_01,0,40,walk\n"   // good
      "nope,0,40,walk\n"      // 3: unknown take
      "run_02,10,5,\n"        // 4: reversed range and empty symbol
      "run_02,0,10,run\n"     // good
      "walk_01,0,200,x y\n";  // 6: past the end, white space
  const auto r = Csv(text);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(r.error().message,
            "labels.csv:3:1: unknown take 'nope'\n"
            "labels.csv:4:8: expected first < end, found first 10, end 5: an empty range\n"
            "labels.csv:4:13: expected a symbol, found an empty one\n"
            "labels.csv:6:11: expected end <= 120 (the frames of take 'walk_01' (take:1)), "
            "found 200\n"
            "labels.csv:6:15: expected a symbol without white space, found 'x y'\n"
            "labels.csv: 5 problem(s) in 3 row(s); no row was applied");
}

TEST(LabelTrackValidation, LongListsAreCut) {
  std::string text = "take,first,end,symbol\n";
  for (int i = 0; i < 25; ++i) text += "nope,0,1,x\n";
  const auto r = Csv(text);
  ASSERT_FALSE(r.ok());
  const std::string& m = r.error().message;
  EXPECT_NE(m.find("labels.csv:21:1: unknown take"), std::string::npos);
  EXPECT_EQ(m.find("labels.csv:22:1:"), std::string::npos);
  EXPECT_NE(m.find("... and 5 more problems\nlabels.csv: 25 problem(s) in 25 row(s)"),
            std::string::npos);
}

// ---- JSON rows -----------------------------------------------------------------------------

TEST(LabelTrackJson, ReadsRowsWithEveryKindOfTakeReference) {
  const std::string text =
      "\xEF\xBB\xBF"
      R"([
  {"take": "take:3", "first": 10, "end": 40, "symbol": "jump", "performer": "ana"},
  {"take": 2, "first": 0, "end": 60.0, "symbol": "run", "tags": ["fast", "outdoor"]},
  {"symbol": "walk", "end": 40, "first": 0, "take": "walk_01", "note": ""}
])";
  const auto rows = Json(text);
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  ExpectSameLabels(
      *rows, {Row(3, 10, 40, "jump", {{"performer", "ana"}}),
              Row(2, 0, 60, "run", {{"tags", R"(["fast","outdoor"])"}}), Row(1, 0, 40, "walk")});
  EXPECT_EQ((*rows)[0].line, 2u);
  EXPECT_EQ((*rows)[2].line, 4u);
}

TEST(LabelTrackJson, SyntaxErrorsAreLocated) {
  auto r = Json("[\n  {\"take\": 1, \"first\": 0,, \"end\": 4}\n]");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("labels.json:2:26: invalid JSON: syntax error", 0), 0u)
      << r.error().message;
  r = Json("[\r\n{\"take\": 1,\r\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("labels.json:3:1: invalid JSON", 0), 0u) << r.error().message;
  r = Json("[{\"take\": 1, \"first\": 0,\n \"end\": 1e400, \"symbol\": \"x\"}]");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message,
            "labels.json:2:9: expected a number within the range of a double, found '1e400'");
  r = Json("[{\"take\": \"\xFF\"}]");  // nlohmann quotes the bad byte: it must not reach the log
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("labels.json:1:12: invalid JSON: syntax error", 0), 0u)
      << r.error().message;
  EXPECT_NE(r.error().message.find("\\xff"), std::string::npos) << r.error().message;
  r = Json(std::string(100, '[') + std::string(100, ']'));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message,
            "labels.json:1:65: JSON nested deeper than 64 levels of arrays and objects (expected "
            "at most 64, found more)");
}

TEST(LabelTrackJson, SemanticErrorsPointAtTheValue) {
  const std::string text =
      "[\n"
      "  {\"take\": \"walk_01\", \"first\": 0, \"end\": 40, \"symbol\": \"walk\"},\n"
      "  {\"take\": \"walk_01\",\n"
      "   \"first\": 50,\n"
      "   \"end\": 10.5, \"symbol\": \"a b\"},\n"
      "  {\"take\": -1, \"first\": \"0\", \"end\": 4, \"symbol\": 7},\n"
      "  {\"take\": 1, \"first\": 0, \"symbol\": \"x\"},\n"
      "  \"walk\"\n"
      "]";
  const auto r = Json(text);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message,
            "labels.json:5:11: expected a whole frame number for 'end', found '10.5'\n"
            "labels.json:5:27: expected a symbol without white space, found 'a b'\n"
            "labels.json:6:12: expected a take (an id or a name), found -1\n"
            "labels.json:6:25: expected a frame number for 'first', found the string '0'\n"
            "labels.json:6:50: expected a symbol string, found 7\n"
            "labels.json:7:3: expected a member \"end\" in the row, found none\n"
            "labels.json:8:3: expected a label row {\"take\", \"first\", \"end\", \"symbol\"}, "
            "found the string 'walk'\n"
            "labels.json: 7 problem(s) in 4 row(s); no row was applied")
      << r.error().message;
}

TEST(LabelTrackJson, DuplicateKeysAndWrongShapesAreRefused) {
  auto r = Json("[{\"take\": 1, \"first\": 0, \"end\": 4, \"symbol\": \"a\", \"first\": 2}]");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message,
            "labels.json:1:51: expected each key once per object, found 'first' again");
  r = Json("\n {\"take\": 1}");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "labels.json:2:2: expected an array of label rows, found an object");
}

// ---- BABEL ---------------------------------------------------------------------------------

// One sequence as BABEL's train.json holds it (babel_sid 7692, CMU 141_05).
const char kBabelSequence[] = R"({
  "7692": {
    "babel_sid": 7692,
    "url": "https://babel-renders.s3.eu-central-1.amazonaws.com/007692.mp4",
    "feat_p": "CMU/CMU/141/141_05_poses.npz",
    "dur": 3.83,
    "seq_ann": {"babel_lid": "da9d", "anntr_id": "30bf", "mul_act": true,
                "labels": [{"seg_id": "082c", "act_cat": ["jump"], "proc_label": "jump",
                            "raw_label": "jump"}]},
    "frame_ann": {"babel_lid": "59ad", "anntr_id": "eab5", "mul_act": true,
      "labels": [
        {"seg_id": "daf9", "act_cat": ["hop"], "proc_label": "hop left",
         "raw_label": "hopping left", "start_t": 1, "end_t": 2},
        {"seg_id": "7b17", "act_cat": ["hop"], "proc_label": "hop right",
         "raw_label": "hopping right", "start_t": 2, "end_t": 3},
        {"seg_id": "7068", "act_cat": ["stand"], "proc_label": "stand",
         "raw_label": "standing", "start_t": 0, "end_t": 1},
        {"seg_id": "f0cd", "act_cat": ["stand"], "proc_label": "stand",
         "raw_label": "standing", "start_t": 3, "end_t": 3.834}
      ]}
  }
})";

TEST(LabelTrackBabel, ReadsFrameLabelsOfARealSequence) {
  const auto rows = Babel(kBabelSequence);
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  // 141_05 has 115 frames at 30 fps (3.833 s): end_t 3.834 is 115.02 frames, within the take.
  ExpectSameLabels(*rows, {Row(12, 30, 60, "hop_left", {{"seg_id", "daf9"}}),
                           Row(12, 60, 90, "hop_right", {{"seg_id", "7b17"}}),
                           Row(12, 0, 30, "stand", {{"seg_id", "7068"}}),
                           Row(12, 90, 115, "stand", {{"seg_id", "f0cd"}})});
  EXPECT_EQ((*rows)[0].line, 12u);
}

TEST(LabelTrackBabel, LabelFieldIsAnOption) {
  LabelTrackOptions options;
  options.babel_label = BabelLabel::kRawLabel;
  auto rows = Babel(kBabelSequence, options);
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  EXPECT_EQ((*rows)[0].symbol, "hopping_left");
  options.babel_label = BabelLabel::kActCat;
  rows = Babel(kBabelSequence, options);
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  EXPECT_EQ((*rows)[0].symbol, "hop");
}

TEST(LabelTrackBabel, SequenceLabelSpansTheTakeWhenThereAreNoFrameLabels) {
  const auto rows = Babel(R"({"9": {"feat_p": "KIT/3/walk_01_poses.npz", "frame_ann": null,
      "seq_ann": {"labels": [{"proc_label": " walk  forward ", "act_cat": ["walk"]}]}}})");
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  ExpectSameLabels(*rows, {Row(1, 0, 120, "walk_forward")});
}

TEST(LabelTrackBabel, ExtraFilesUseTheFirstAnnotator) {
  const auto rows = Babel(R"({"9": {"feat_p": "x/run_02_poses.npz", "frame_anns": [
      {"labels": [{"proc_label": "run", "start_t": 0, "end_t": 2}]},
      {"labels": [{"proc_label": "jog", "start_t": 0, "end_t": 1}]}]}})");
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  ExpectSameLabels(*rows, {Row(2, 0, 60, "run")});
}

TEST(LabelTrackBabel, TakeMappingRules) {
  const std::string seq = R"({"take": "run_02", "feat_p": "CMU/CMU/141/141_05_poses.npz",
      "seq_ann": {"labels": [{"proc_label": "x"}]}})";
  auto rows = Babel("{\"7\": " + seq + "}");  // "take" wins over feat_p
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  EXPECT_EQ((*rows)[0].take_id, 2);
  LabelTrackOptions options;
  options.babel_takes["CMU/CMU/141/141_05_poses.npz"] = "take:3";  // options win over both
  rows = Babel("{\"7\": " + seq + "}", options);
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  EXPECT_EQ((*rows)[0].take_id, 3);
  options.babel_takes["7"] = "walk_01";  // by key before feat_p
  rows = Babel("{\"7\": " + seq + "}", options);
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  EXPECT_EQ((*rows)[0].take_id, 1);
}

TEST(LabelTrackBabel, UnknownSequencesAreErrorsUnlessSkipped) {
  const std::string text =
      "{\"1\": {\"feat_p\": \"CMU/CMU/141/141_05_poses.npz\",\n"
      "  \"seq_ann\": {\"labels\": [{\"proc_label\": \"jump\"}]}},\n"
      " \"2\": {\"feat_p\": \"CMU/CMU/01/01_01_poses.npz\",\n"
      "  \"seq_ann\": {\"labels\": [{\"proc_label\": \"walk\"}]}}}";
  ExpectOneProblem(Babel(text), "babel.json:3:7: ",
                   "sequence '2': unknown take '01_01' (from feat_p "
                   "'CMU/CMU/01/01_01_poses.npz')");
  LabelTrackOptions options;
  options.skip_unknown_babel_sequences = true;
  const auto rows = Babel(text, options);
  ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
  ExpectSameLabels(*rows, {Row(12, 0, 115, "jump")});
}

// A segment of run_02 (60 frames, 2 s at 30 fps) or of take 3 (100 frames at 0.04 s).
Result<std::vector<LabelRow>> Segment(const std::string& take, const std::string& start,
                                      const std::string& end) {
  return Babel("{\"1\": {\"take\": \"" + take +
               "\", \"frame_ann\": {\"labels\": [{\"proc_label\": "
               "\"s\", \"start_t\": " +
               start + ", \"end_t\": " + end + "}]}}}");
}

TEST(LabelTrackBabel, SecondsRoundToTheNearestFrameAndHalvesRoundUp) {
  struct Case {
    const char* take;
    const char* start;
    const char* end;
    uint32_t first, last;
  };
  const Case cases[] = {
      {"take:3", "0.02", "0.06", 1, 2},        // 0.5 and 1.5 frames exactly: up
      {"take:3", "0.0199", "0.0601", 0, 2},    // just below and above a half
      {"run_02", "0.05", "0.95", 2, 29},       // 1.5 and 28.5 frames: up
      {"run_02", "0.0166666666", "1", 1, 30},  // 0.499999998 frames: a half written in decimals
      {"run_02", "0.049", "0.951", 1, 29},     // 1.47 and 28.53
      {"run_02", "0", "2", 0, 60},             // end_t equal to the duration: the last frame
      {"run_02", "1", "2.09", 30, 60},         // 0.09 s past the end: clamped
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.take) + " " + c.start + " " + c.end);
    const auto rows = Segment(c.take, c.start, c.end);
    ASSERT_TRUE(rows.ok()) << ErrorOf(rows);
    ASSERT_EQ(rows->size(), 1u);
    EXPECT_EQ((*rows)[0].first, c.first);
    EXPECT_EQ((*rows)[0].end, c.last);
  }
}

TEST(LabelTrackBabel, TimeErrorsAreLocated) {
  ExpectOneProblem(Segment("run_02", "1", "2.2"), "babel.json:1:94: ",
                   "expected end_t <= 2 s (take 'run_02' (take:2) has 60 frames of "
                   "0.03333333333333333 s), found 2.2: past the end by more than 0.1 s");
  ExpectOneProblem(Segment("run_02", "1", "1.01"), "babel.json:1:82: ",
                   "expected first < end, found first 30, end 30: an empty range (from start_t "
                   "1 s, end_t 1.01 s)");
  ExpectOneProblem(Segment("run_02", "-0.5", "1"), "babel.json:1:82: ",
                   "expected a time in seconds >= 0 for \"start_t\", found -0.5");
  ExpectOneProblem(Segment("run_02", "\"1\"", "1"), "babel.json:1:82: ", "found the string '1'");
}

TEST(LabelTrackBabel, OverlapsAreRefusedUnlessAllowed) {
  const std::string text = R"({"1": {"take": 2, "frame_ann": {"labels": [
    {"proc_label": "walk", "start_t": 0, "end_t": 2},
    {"proc_label": "wave", "start_t": 0.5, "end_t": 1}]}}})";
  ExpectOneProblem(Babel(text), "babel.json:3:5: ", "rows at lines 2 and 3 overlap");
  LabelTrackOptions options;
  options.allow_overlaps = true;
  EXPECT_TRUE(Babel(text, options).ok());
}

// ---- writing and round trips ---------------------------------------------------------------

std::vector<LabelRow> TrickyRows() {
  return {Row(1, 0, 40, "walk", {{"performer", "ana"}, {"note", "said \"hi\", then\nleft"}}),
          Row(1, 40, 120, "pass,\"high\""),
          Row(3, 5, 100, "#jump", {{"tags", " padded "}, {"performer", "bo,b"}}),
          Row(4, 0, 10, "dup_take", {{"seg_id", "f0cd"}}), Row(12, 1, 115, "hop_left")};
}

TEST(LabelTrackWrite, RoundTripsEveryFormat) {
  for (const LabelFormat format : {LabelFormat::kCsv, LabelFormat::kJson, LabelFormat::kBabel}) {
    SCOPED_TRACE(std::string(LabelFormatName(format)));
    const auto text = WriteLabelTrack(TrickyRows(), format, kTakes);
    ASSERT_TRUE(text.ok()) << text.error().message;
    const auto rows = ParseLabelTrack(*text, "out", format, kTakes);
    ASSERT_TRUE(rows.ok()) << ErrorOf(rows) << "\n" << *text;
    ExpectSameLabels(*rows, TrickyRows());
    const auto again = WriteLabelTrack(*rows, format, kTakes);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(*again, *text);
  }
}

TEST(LabelTrackWrite, CsvTextIsWhatASpreadsheetExpects) {
  const auto text = WriteLabelTrack(TrickyRows(), LabelFormat::kCsv, kTakes);
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(*text,
            "take,first,end,symbol,note,performer,seg_id,tags\n"
            "walk_01,0,40,walk,\"said \"\"hi\"\", then\nleft\",ana,,\n"
            "walk_01,40,120,\"pass,\"\"high\"\"\",,,,\n"
            "\"jump, \"\"high\"\"\",5,100,\"#jump\",,\"bo,b\",,\" padded \"\n"
            "take:4,0,10,dup_take,,,f0cd,\n"
            "141_05,1,115,hop_left,,,,\n");
}

TEST(LabelTrackWrite, JsonHasOneRowPerLine) {
  const std::vector<LabelRow> rows = {Row(2, 0, 6, "run"), Row(5, 1, 2, "x", {{"a", "1"}})};
  const auto text = WriteLabelTrack(rows, LabelFormat::kJson, kTakes);
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(
      *text,
      "[\n  {\"take\": \"run_02\", \"first\": 0, \"end\": 6, \"symbol\": \"run\"},\n"
      "  {\"take\": \"take:5\", \"first\": 1, \"end\": 2, \"symbol\": \"x\", \"a\": \"1\"}\n]\n");
  EXPECT_EQ(*WriteLabelTrack({}, LabelFormat::kJson, kTakes), "[]\n");
}

TEST(LabelTrackWrite, BabelSecondsAreFramesTimesFrameTime) {
  const std::vector<LabelRow> rows = {Row(3, 5, 100, "jump")};
  const auto text = WriteLabelTrack(rows, LabelFormat::kBabel, kTakes);
  ASSERT_TRUE(text.ok());
  EXPECT_NE(text->find("\"start_t\": 0.2"), std::string::npos) << *text;
  EXPECT_NE(text->find("\"end_t\": 4.0"), std::string::npos) << *text;
  EXPECT_NE(text->find("\"dur\": 4.0"), std::string::npos) << *text;
  EXPECT_NE(text->find("\"babel_sid\": 3"), std::string::npos) << *text;
}

// BABEL → frames → BABEL → frames: only the first conversion rounds; the second gives the same
// frames for arbitrary times, frame rates and lengths.
TEST(LabelTrackWrite, BabelRoundTripIsStable) {
  std::mt19937 random(20240611);
  const double frame_times[] = {1.0 / 24, 1.0 / 30, 0.0083333, 1.0 / 120, 0.04, 1.0 / 60};
  for (int trial = 0; trial < 300; ++trial) {
    const double ft = frame_times[random() % 6];
    const uint32_t frames = 1 + random() % 200000;
    const std::vector<TakeInfo> takes = {{7, "t", frames, ft}};
    const double duration = frames * ft;
    const double a = duration * (random() % 1000000) / 1e6;
    const double b = a + (duration - a) * (random() % 1000001) / 1e6;
    const std::string text =
        "{\"7\": {\"take\": 7, \"frame_ann\": {\"labels\": [{\"proc_label\": "
        "\"s\", \"start_t\": " +
        std::to_string(a) + ", \"end_t\": " + std::to_string(b) + "}]}}}";
    const auto first = ParseLabelTrack(text, "b.json", LabelFormat::kBabel, takes);
    if (!first.ok()) {  // a range shorter than a frame rounds to nothing: must say so
      EXPECT_NE(first.error().message.find("an empty range"), std::string::npos)
          << first.error().message;
      continue;
    }
    const auto written = WriteLabelTrack(*first, LabelFormat::kBabel, takes);
    ASSERT_TRUE(written.ok());
    const auto second = ParseLabelTrack(*written, "b.json", LabelFormat::kBabel, takes);
    ASSERT_TRUE(second.ok()) << ErrorOf(second);
    ExpectSameLabels(*second, *first);
  }
}

TEST(LabelTrackWrite, UnknownTakeIsNotFound) {
  const std::vector<LabelRow> rows = {Row(42, 0, 1, "x")};
  const auto text = WriteLabelTrack(rows, LabelFormat::kCsv, kTakes);
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(text.error().message, "cannot write label row: no take has id 42");
}

// ---- format detection ----------------------------------------------------------------------

TEST(LabelTrackFormat, DetectsFromExtensionAndContent) {
  EXPECT_EQ(*DetectLabelFormat("a.CSV", "[not json"), LabelFormat::kCsv);
  EXPECT_EQ(*DetectLabelFormat("a.json", "\xEF\xBB\xBF\n  [ ]"), LabelFormat::kJson);
  EXPECT_EQ(*DetectLabelFormat("train.json", "{\"1\": {}}"), LabelFormat::kBabel);
  EXPECT_EQ(*DetectLabelFormat("labels", "take,first,end,symbol"), LabelFormat::kCsv);
  EXPECT_EQ(*DetectLabelFormat("labels.txt", "[]"), LabelFormat::kJson);
  const auto bad = DetectLabelFormat("x.json", "\n  take,first");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message,
            "x.json:2:3: expected '[' (label rows) or '{' (BABEL sequences), found 't'");
  EXPECT_EQ(LabelFormatFromName("BABEL"), LabelFormat::kBabel);
  EXPECT_EQ(LabelFormatFromName("xml"), std::nullopt);
}

// ---- robustness ----------------------------------------------------------------------------

// "file:LINE:COLUMN: message" (without std::regex, which GCC 12 warns about under sanitizers).
bool Located(const std::string& message, const std::string& file, size_t* line, size_t* column) {
  if (message.rfind(file + ":", 0) != 0) return false;
  const char* p = message.c_str() + file.size() + 1;
  char* stop = nullptr;
  *line = std::strtoul(p, &stop, 10);
  if (stop == p || *stop != ':') return false;
  p = stop + 1;
  *column = std::strtoul(p, &stop, 10);
  return stop != p && std::string_view(stop).starts_with(": ") && stop[2] != '\0';
}

size_t LineCount(const std::string& text) {  // as the parser counts: LF, CRLF or a lone CR
  size_t lines = 1;
  for (size_t k = 0; k < text.size(); ++k) {
    lines += text[k] == '\n' || (text[k] == '\r' && (k + 1 == text.size() || text[k + 1] != '\n'));
  }
  return lines;
}

// Seeded mutations of valid files: every result is either valid rows or an error located as
// "file:line:column: " with the line inside the file.
TEST(LabelTrackFuzz, MutatedInputsParseOrGiveALocatedError) {
  const auto csv = WriteLabelTrack(TrickyRows(), LabelFormat::kCsv, kTakes);
  const auto json = WriteLabelTrack(TrickyRows(), LabelFormat::kJson, kTakes);
  const std::string seeds[] = {*csv, *json, kBabelSequence};
  const LabelFormat formats[] = {LabelFormat::kCsv, LabelFormat::kJson, LabelFormat::kBabel};
  const std::string alphabet = ",\"\r\n{}[]:0123456789.-e #\\x\xEF\xBB\xBF";
  std::mt19937 random(12345);
  size_t parsed = 0, rejected = 0;
  for (int i = 0; i < 6000; ++i) {
    const int which = i % 3;
    std::string text = seeds[which];
    for (uint32_t edits = 1 + random() % 4; edits > 0; --edits) {
      const size_t at = random() % (text.size() + 1);
      const uint32_t kind = random() % 4;
      const uint32_t value = random();
      const uint32_t length = random() % 16;
      if (kind == 0) {
        text.insert(at, 1, alphabet[value % alphabet.size()]);
      } else if (kind == 1) {
        text.erase(at, 1 + length % 8);
      } else if (kind == 2 && at < text.size()) {
        text[at] = static_cast<char>(value % 256);
      } else if (kind == 3 && !text.empty()) {
        text.insert(at, text.substr(value % text.size(), length));  // repeat a piece
      }
    }
    // Mostly the seed's own format; every seventh run reads it as another format.
    const LabelFormat format = formats[(which + (i % 7 == 0 ? 1 : 0)) % 3];
    const auto rows = ParseLabelTrack(text, "fuzz", format, kTakes);
    if (rows.ok()) {
      ++parsed;
      for (const LabelRow& row : *rows) {
        const auto take = std::find_if(kTakes.begin(), kTakes.end(),
                                       [&](const TakeInfo& t) { return t.id == row.take_id; });
        ASSERT_NE(take, kTakes.end());
        ASSERT_LT(row.first, row.end);
        ASSERT_LE(row.end, take->frames);
        ASSERT_FALSE(row.symbol.empty());
        ASSERT_GE(row.line, 1u);
      }
      continue;
    }
    ++rejected;
    const std::string& message = rows.error().message;
    size_t line = 0, column = 0;
    ASSERT_TRUE(Located(message, "fuzz", &line, &column)) << message;
    ASSERT_GE(column, 1u) << message;
    ASSERT_LE(line, LineCount(text)) << message;
  }
  EXPECT_GT(parsed, 100u);     // the mutations leave many files valid...
  EXPECT_GT(rejected, 1000u);  // ...and break many
}

}  // namespace
}  // namespace mogra
