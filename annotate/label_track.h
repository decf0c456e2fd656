// Label tracks: clip ranges with symbols, kept outside mogra (a spreadsheet, a JSON file, a BABEL
// annotation file), read into validated rows and written back. Pure functions: no database, no
// files; the caller reads the text and applies the rows (issue 3, `mogra segment --method labels`).
//
// Three formats, all describing rows "take, frames [first, end), symbol":
//
//  kCsv   A header row naming the columns take, first, end, symbol (any order, names matched
//         case-insensitively), then one row per clip. Other named columns (performer, tags,
//         note, ...) are carried in LabelRow::extras; columns with an empty name are ignored.
//         RFC 4180 quoting (fields with commas, quotes "" or line breaks), CRLF, LF or CR line
//         ends, a UTF-8 byte-order mark, blank lines and lines starting with '#' are accepted.
//         Unquoted fields are trimmed of spaces and tabs. A row may stop before trailing extra
//         columns, and surplus empty cells (a spreadsheet's padding) are ignored.
//  kJson  An array of row objects: {"take": "take:3" | 3 | "walk_01", "first": 10, "end": 40,
//         "symbol": "walk"}. Other members are carried in extras (strings as they are, other
//         values as their JSON text).
//  kBabel BABEL annotations (Punnakkal et al., CVPR 2021, babel.is.tue.mpg.de): an object of
//         sequences keyed by babel_sid, each with "feat_p", "dur", "seq_ann" and "frame_ann";
//         frame_ann.labels holds segments {"start_t", "end_t" (seconds), "proc_label",
//         "raw_label", "act_cat": [...], "seg_id"}. The "extra_*" files' lists "frame_anns" /
//         "seq_anns" are read too (the first annotator's set). See ParseLabelTrack for the
//         sequence → take mapping and the seconds → frames rounding.
//
// Takes are named by id ("take:12", "12", or a JSON integer) or by name ("walk_01"). A text made
// only of digits is always an id; a name shared by several takes is ambiguous and rejected.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/result.h"

namespace mogra {

// What the caller knows about each take of the library (from the catalog).
struct TakeInfo {
  int64_t id = 0;
  std::string name;
  uint32_t frames = 0;
  double frame_time = 0.0;  // seconds per frame; needed (> 0) only for BABEL
};

// One clip of a label track. Frames [first, end) of take `take_id`, end exclusive.
struct LabelRow {
  int64_t take_id = 0;
  uint32_t first = 0;
  uint32_t end = 0;
  std::string symbol;
  // Other columns or members by name (performer, tags, note, BABEL's seg_id, ...). Empty values
  // count as absent, so that a CSV cell left blank reads back the same as a missing member.
  std::map<std::string, std::string> extras;
  size_t line = 0;  // where the row starts in its file (1-based); 0 for rows not read from text

  // Equal content; `line` is where a row came from, not what it says.
  bool SameLabel(const LabelRow& other) const {
    return take_id == other.take_id && first == other.first && end == other.end &&
           symbol == other.symbol && extras == other.extras;
  }
};

enum class LabelFormat { kCsv, kJson, kBabel };

// "csv", "json", "babel", and back (for a --format option); nullopt for other names.
std::string_view LabelFormatName(LabelFormat format);
std::optional<LabelFormat> LabelFormatFromName(std::string_view name);

// The format of `text`: ".csv" files are CSV; otherwise text whose first character (after a BOM
// and white space) is '[' is JSON rows and '{' is BABEL. A ".json" file starting with anything
// else is an error located at that character; files with other extensions fall back to CSV.
Result<LabelFormat> DetectLabelFormat(std::string_view file_name, std::string_view text);

// Which BABEL field becomes the symbol. Runs of white space in it become one '_'
// ("hop left" → "hop_left"), because symbols are single words in mogra's grammars.
enum class BabelLabel { kProcLabel, kRawLabel, kActCat /* the first act_cat */ };

struct LabelTrackOptions {
  // Rows of the same take may overlap (e.g. BABEL's simultaneous "walk" and "wave"). Exact
  // duplicates are rejected either way.
  bool allow_overlaps = false;
  // At most this many problems are spelled out in the error; the count covers all of them.
  size_t max_reported_problems = 20;

  // ---- BABEL only ----
  BabelLabel babel_label = BabelLabel::kProcLabel;
  // Sequence → take, by the sequence's key (its babel_sid) or its feat_p; the value is a take
  // reference ("take:12", "12", or a name). Takes precedence over the file's own fields.
  std::map<std::string, std::string> babel_takes;
  // Sequences whose take cannot be found are skipped instead of rejected (a BABEL file covers
  // thousands of AMASS sequences; a library usually holds a few of them).
  bool skip_unknown_babel_sequences = false;
  // An end_t past the take's duration by at most this much is clamped to the last frame
  // (annotators' end marks overshoot by a few milliseconds: end_t 3.834 for a 3.83 s sequence).
  // More than this is an error: it usually means the wrong take or frame rate.
  double babel_overrun_seconds = 0.1;
};

// Reads a label track. `file_name` is used only in messages, which start with
// "file:line:column: " and say what was expected and what was found.
//
// Every row is validated: the take exists (and is not ambiguous), frames are whole numbers
// within 0 <= first < end <= take frames (and fit 32 bits), the symbol is non-empty with no
// white space, no row duplicates another, and rows of one take do not overlap unless
// options.allow_overlaps (both lines are named). All or nothing: if any row is bad the result is
// an error listing every problem (up to max_reported_problems), and no row is returned.
// On success, rows come in file order, each with the line it starts on.
//
// BABEL sequence → take, the first that applies: options.babel_takes (by sequence key, then by
// feat_p); the sequence's "take" member (written by WriteLabelTrack); the file stem of feat_p
// without a trailing "_poses" ("CMU/CMU/141/141_05_poses.npz" → the take named "141_05", as a
// CMU BVH conversion is named).
// BABEL segments: frame_ann (or the first of frame_anns) when present; otherwise each seq_ann
// label spans the whole take, as BABEL specifies for sequences with one action.
// BABEL seconds → frames: first = R(start_t / frame_time), end = R(end_t / frame_time), where
// R rounds to the nearest frame boundary and an exact half rounds up (a quotient within 1e-6 of
// a half counts as the half, so decimal noise cannot decide a tie). Both ends use the same R, so
// abutting segments stay abutting: no frame is lost or labelled twice at a shared boundary. Each
// boundary moves by at most half a frame. (BABEL's own scripts label frame n when
// start_t <= n × dt < end_t, a ceiling; that can differ from R by one frame at a boundary. R is
// used because a ceiling is at the mercy of decimal noise: 8.3 s at 30 fps is
// 249.00000000000003 frames, whose ceiling is 250, and because it makes the write-back exact.)
// end is then clamped to the take's frames (see babel_overrun_seconds); a segment shorter than
// about one frame can round to an empty range, which is an error.
Result<std::vector<LabelRow>> ParseLabelTrack(std::string_view text, std::string_view file_name,
                                              LabelFormat format, std::span<const TakeInfo> takes,
                                              const LabelTrackOptions& options = {});

// Writes rows in `format`, ending with "\n". Takes are written by name when the name reads back
// to the same take, else as "take:<id>". Every row's take must be in `takes` (kNotFound if not).
// Extras are written as columns (CSV, the union of all rows' names, sorted) or string members;
// an extra named like one of the format's own fields is not written.
//
// BABEL: one sequence per take (key and babel_sid = take id, "take", "feat_p" = name,
// "dur" = frames × frame_time), segments in row order with start_t = first × frame_time and
// end_t = end × frame_time written as the shortest text that reads back to the same double.
// Reading them back gives the same frames: t / frame_time is then within 1e-6 of the integer.
// So BABEL → frames → BABEL → frames is stable: only the first conversion rounds.
//
// ParseLabelTrack(WriteLabelTrack(rows)) gives back rows (SameLabel) for every format when the
// rows are valid and, for BABEL, grouped by take (BABEL groups segments per sequence).
Result<std::string> WriteLabelTrack(std::span<const LabelRow> rows, LabelFormat format,
                                    std::span<const TakeInfo> takes);

}  // namespace mogra
