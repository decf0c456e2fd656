// Label tracks in the three formats, on arbitrary text, against a small library of takes.
#include <string>
#include <vector>

#include "annotate/label_track.h"
#include "fuzz/fuzz_targets.h"

namespace mogra::fuzz {

int LabelTrack(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const std::vector<TakeInfo> kTakes = {
      {1, "walk_01", 120, 1.0 / 120},
      {2, "141_05", 300, 1.0 / 30},
      {3, "12", 50, 0.01},
      {4, "walk_01", 10, 1.0 / 60},  // a duplicate name: ambiguous by name
  };
  (void)DetectLabelFormat("fuzz.json", text);
  (void)DetectLabelFormat("fuzz.csv", text);
  for (LabelFormat format : {LabelFormat::kCsv, LabelFormat::kJson, LabelFormat::kBabel}) {
    for (bool overlaps : {false, true}) {
      LabelTrackOptions options;
      options.allow_overlaps = overlaps;
      options.skip_unknown_babel_sequences = overlaps;
      options.babel_label = overlaps ? BabelLabel::kActCat : BabelLabel::kProcLabel;
      auto rows = ParseLabelTrack(text, "fuzz", format, kTakes, options);
      if (!rows.ok()) continue;
      // Written back and read again: the same rows (BABEL groups rows by take, so only CSV and
      // JSON rows keep any order).
      auto written = WriteLabelTrack(rows.value(), format, kTakes);
      Check(written.ok(), "accepted rows write back");
      if (format == LabelFormat::kBabel) continue;
      auto again = ParseLabelTrack(written.value(), "written", format, kTakes, options);
      Check(again.ok(), "written rows read back");
      Check(again->size() == rows->size(), "as many rows read back");
      for (size_t i = 0; i < rows->size(); ++i)
        Check((*again)[i].SameLabel((*rows)[i]), "the same rows read back");
    }
  }
  return 0;
}

}  // namespace mogra::fuzz
