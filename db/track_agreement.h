// Agreement between two label tracks of the library (`mogra agreement`, GET /api/agreement): which
// takes are compared, their clips loaded from the catalog, and annotate/agreement.h's metric over
// them. The CLI and the annotator call this and print or send TrackAgreementJson.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "annotate/agreement.h"
#include "core/result.h"
#include "db/clips.h"
#include "db/library.h"

namespace mogra {

struct TrackAgreementQuery {
  std::optional<std::string> track_a, track_b;  // nullopt: the default track
  // The takes to compare. Empty: every take on which both tracks have at least one clip (a take
  // only one annotator has labelled yet is left out and listed, not counted as disagreement).
  std::vector<int64_t> takes;
  bool confirmed_only = false;  // compare confirmed clips only (proposals count as unlabelled)
  AgreementOptions options;
};

struct TrackAgreement {
  std::optional<std::string> track_a, track_b;
  std::vector<int64_t> takes;  // compared, by id
  // Left out (no take list given): takes with clips on one of the two tracks only.
  std::vector<int64_t> only_a, only_b;
  bool confirmed_only = false;
  AgreementReport report;
};

// kInvalidInput when both name one track; kNotFound for a take that does not exist.
Result<TrackAgreement> CompareTracks(Library& library, const TrackAgreementQuery& query);

// The label tracks in use (ListTracks) as `mogra tracks --json` and GET /api/tracks send them:
// [{track, default, clips, confirmed, takes}].
nlohmann::json TracksJson(const std::vector<TrackUse>& tracks);

// The report in the JSON vocabulary of docs/json.md ("take:N" references, null for an undefined
// kappa with a "*_undefined" reason, null for the unlabelled category's symbol).
nlohmann::json TrackAgreementJson(const TrackAgreement& agreement);

}  // namespace mogra
