// The transition index on disk: <db>/index/, tied to the catalog revision it was built from.
//
//   index/manifest.json       format, catalog revision, options (window, weights, FLANN), the
//                             normaliser's scales, counts, and the name, size and SHA-256 of:
//   index/boundaries-<tag>.bin  the clip table and the raw start and end features
//   index/flann-<tag>.bin       every FLANN sub-index in FLANN's own saved form
//   index/.lock               flock'ed while an index is written
//
// Loading reads the features and the saved FLANN trees: it loads no take and computes no
// feature. Every file is written with WriteFileAtomically; the data files carry a fresh tag and
// the manifest is written last, so a crash leaves the previous index intact (plus, at worst,
// unreferenced files that the next save removes). Files are checked against the manifest's sizes
// and hashes before FLANN reads them: a corrupt index is an error (kCorrupt), never a crash.
//
// Staleness: the index is fresh when its catalog revision equals Library::CatalogRevision (which
// every change of takes, clips, events or relations bumps); otherwise it is stale.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/result.h"
#include "db/library.h"
#include "synth/transition_index.h"

namespace mogra {

// 2: k-means trees, sub-indexes only above the exhaustive threshold, the "search" section.
inline constexpr int kIndexFormatVersion = 2;

std::string IndexDirectory(const Library& library);

// Writes `index` under `directory` (created if missing) for catalog revision
// index.boundaries().catalog_revision.
Status SaveTransitionIndex(const TransitionIndex& index, const std::string& directory);
// Reads an index saved by SaveTransitionIndex. kNotFound when there is none; kCorrupt when a
// file is missing, truncated, or does not match the manifest.
Result<TransitionIndex> LoadTransitionIndex(const std::string& directory);
// The "search" section of the manifest: threshold, where it came from, and per candidate range
// (every symbol, "*" = all rows) the rows, the search chosen and why.
nlohmann::json TransitionSearchJson(const TransitionIndex& index);

enum class IndexState {
  kFresh,
  kStale,    // built from another catalog revision
  kMissing,  // never built; `expected` says whether the library has labelled clips
  kCorrupt,  // unreadable manifest or data files that do not match it
};
struct IndexStatus {
  IndexState state = IndexState::kMissing;
  bool expected = false;        // the library has clips with a symbol
  int64_t built_revision = -1;  // from the manifest, -1 when unknown
  int64_t catalog_revision = 0;
  size_t clips = 0;     // in the saved index
  std::string message;  // one line a person can act on
};
// Reads the manifest and verifies the data files' sizes and hashes (no FLANN, no features).
Result<IndexStatus> CheckTransitionIndex(Library& library);
const char* IndexStateName(IndexState state);

struct EnsureOptions {
  bool rebuild = false;  // build even when the saved index is fresh
  TransitionIndexOptions index;
  BoundaryFeatureOptions features;
  std::function<void(size_t, size_t)> progress;  // takes done/total while collecting
};
struct EnsureResult {
  TransitionIndex index;
  bool built = false;  // false: loaded from disk
  IndexState previous = IndexState::kMissing;
  double collect_seconds = 0.0, build_seconds = 0.0, save_seconds = 0.0, load_seconds = 0.0;
  size_t reused_takes = 0;  // takes whose features came from the stale index, not loaded
};
// Loads the saved index when it is fresh (and `rebuild` is off), else collects the boundaries
// (reusing a stale index's features for the takes whose clips kept their frames: no take is
// loaded for those), builds and saves a new one. A saved index built with other options than
// `options` is rebuilt only with `rebuild`.
Result<EnsureResult> EnsureTransitionIndex(Library& library, const EnsureOptions& options = {});

// Why `clip_id` has no row in `index`, as the error to report: no such clip (kNotFound), no
// symbol yet (kInvalidInput: label it first), no boundary features (kUnsupported, with the
// reason), else not indexed (kNotFound).
Error WhyNotIndexed(Library& library, const TransitionIndex& index, int64_t clip_id);

}  // namespace mogra
