// Label tracks ↔ the database: what each column of a label row means to the clips, events and
// relations, both ways (`mogra labels export`, `mogra segment --method labels`).
//
// Besides take, first, end and symbol (annotate/label_track.h), a row may carry:
//   status      proposed (default) or confirmed
//   confidence  a number in [0, 1]
//   performer   the clip's own performer (left out when the clip takes its take's)
//   tags        a JSON array of strings (["a", "b, c"]), or words separated by ';'
//   origin      who or what made the clip (default when absent: "labels:FILE")
//   id          the row's name, for relations (the export writes clip:<id>)
//   events      "kind@frame;kind@frame": events at take frames (the export writes those inside
//               the clip's frames)
//   relations   "kind>row" or "kind@frameA>row@frameB": this clip is A, row `row` of the track
//               is B, measured at those take frames (default: the relate rule, db/relate.h)
// Other columns (note, …) are ignored when applying.
//
// Applying the export of a database to it again changes nothing, and applying it to another
// database holding the same takes gives it the same clips, events and relations (ids, times
// and the annotation log aside). Events outside every exported clip are not in the track: the
// export counts them.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "annotate/label_track.h"
#include "core/result.h"
#include "db/clips.h"

namespace mogra {

struct LabelExport {
  std::vector<LabelRow> rows;
  size_t events_written = 0;        // event mentions (an event inside two clips counts twice)
  size_t events_outside_clips = 0;  // events of the exported takes that no exported clip holds
  size_t relations_written = 0;
  size_t relations_left_out = 0;  // relations whose partner clip is not exported (--status)
};

// Rows for the clips matching `query`, in take and frame order, with every column above.
Result<LabelExport> ExportLabelRows(ClipStore& store, const ClipQuery& query);

struct LabelApplyReport {
  SegmentResult clips;  // summed over the takes
  size_t takes = 0;
  size_t events_added = 0, events_present = 0;
  size_t relations_added = 0, relations_present = 0;
  size_t relations_skipped = 0;  // an end clip was skipped (it overlaps a confirmed clip)
};

// Applies `rows` (validated by ParseLabelTrack) as one command: one transaction and one batch of
// the annotation log. Clips go through ClipStore::ReplaceProposed per take (with `mode`), then
// events, then relations. The extra columns are checked first, all rows at once, with
// "file:line: " messages; if any is bad nothing is applied.
Result<LabelApplyReport> ApplyLabelRows(ClipStore& store, const std::vector<LabelRow>& rows,
                                        const std::string& file_name, SegmentMode mode,
                                        const std::string& command);

}  // namespace mogra
