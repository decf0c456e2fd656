// Clips, keyframe events and reciprocal relations: the labelling layer over takes.
//
// A clip is frames [first, end) of a take with a terminal symbol, a status (proposed or
// confirmed), an optional confidence in [0, 1], a performer and free tags. Clips never touch the
// take's data. Events belong to a take frame ((take, frame, kind)), so they survive splits,
// merges and trims; a clip's events are those inside its range.
//
// Every mutating call is one transaction and one batch of the annotation log (who = the
// ClipStore's author). Edits of an existing clip take the row_version the caller last saw
// (`expected_version`); when someone else changed the clip meanwhile the edit fails with
// kConflict and changes nothing. std::nullopt means "the current version" (a single CLI
// command that reads and writes in one transaction).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/result.h"
#include "db/library.h"

namespace mogra {

inline constexpr const char* kProposed = "proposed";
inline constexpr const char* kConfirmed = "confirmed";

struct Clip {
  int64_t id = 0;
  int64_t take_id = 0;
  uint32_t first = 0, end = 0;  // take frames, end exclusive
  std::string symbol;
  std::string status = kProposed;
  std::optional<double> confidence;
  std::optional<std::string> performer;
  std::vector<std::string> tags;
  std::optional<std::string> origin;  // segmenter or person that made it
  int64_t row_version = 1;
  std::string created_at, updated_at;
  uint32_t frames() const { return end - first; }
};

struct NewClip {
  int64_t take_id = 0;
  uint32_t first = 0, end = 0;
  std::string symbol;
  std::string status = kProposed;
  std::optional<double> confidence;
  std::optional<std::string> performer;
  std::vector<std::string> tags;
  std::optional<std::string> origin;
};

struct ClipQuery {
  std::optional<std::string> symbol, status, performer, has_event, related;
  std::optional<int64_t> take_id;
  std::optional<uint32_t> min_frames, max_frames;
};

struct Event {
  int64_t id = 0;
  int64_t take_id = 0;
  uint32_t frame = 0;
  std::string kind;
  std::optional<std::string> origin;
};

struct Relation {
  int64_t id = 0;
  std::string kind;  // "pass->catch", …
  int64_t clip_a = 0, clip_b = 0;
  std::optional<int64_t> event_a, event_b;
  double dt = 0.0;                                     // seconds, t(event_b) - t(event_a)
  double rel_x = 0.0, rel_z = 0.0, rel_heading = 0.0;  // B in A's root frame: metres, radians
};

struct SegmentResult {
  size_t removed_proposed = 0;  // proposed clips of the take that were replaced
  size_t added = 0;
  size_t kept_confirmed = 0;       // confirmed clips left alone
  size_t skipped_overlapping = 0;  // new clips that would overlap a confirmed one
};

class ClipStore {
 public:
  ClipStore(Library& library, std::string who) : library_(library), who_(std::move(who)) {}

  Result<Clip> Get(int64_t clip_id);
  Result<std::vector<Clip>> Find(const ClipQuery& query);

  Result<Clip> Add(const NewClip& clip);
  // Symbol (and status when `confirm`); confidence is cleared: a person chose it.
  Result<Clip> Label(int64_t clip_id, const std::string& symbol, bool confirm,
                     std::optional<int64_t> expected_version = std::nullopt);
  Result<std::vector<Clip>> Confirm(const std::vector<int64_t>& clip_ids);
  // Machine proposals (label propagation): symbol and confidence of proposed clips, in one batch.
  // Confirmed clips are left alone; returns how many clips changed.
  struct Proposal {
    int64_t clip_id = 0;
    std::string symbol;
    double confidence = 0.0;
  };
  Result<size_t> ApplyProposals(const std::vector<Proposal>& proposals, const std::string& command);
  Result<std::vector<Clip>> ConfirmAbove(double confidence);
  // [first, frame) keeps the id; [frame, end) is a new clip with the same labels.
  Result<std::pair<Clip, Clip>> Split(int64_t clip_id, uint32_t frame,
                                      std::optional<int64_t> expected_version = std::nullopt);
  // Adjacent or overlapping clips of one take and one symbol become one (a's id).
  Result<Clip> Merge(int64_t clip_a, int64_t clip_b);
  Result<Clip> Trim(int64_t clip_id, uint32_t first, uint32_t end,
                    std::optional<int64_t> expected_version = std::nullopt);
  Status Remove(int64_t clip_id, std::optional<int64_t> expected_version = std::nullopt);

  // A segmenter's run over one take: its proposed clips are replaced by `clips`; confirmed
  // clips are never touched, and new clips overlapping one are skipped.
  Result<SegmentResult> ReplaceProposed(int64_t take_id, const std::vector<NewClip>& clips,
                                        const std::string& command);

  Result<Event> AddEvent(int64_t take_id, uint32_t frame, const std::string& kind,
                         const std::optional<std::string>& origin = std::nullopt);
  // Replaces the take's events of these kinds (e.g. contact_left/contact_right from detection).
  Result<size_t> ReplaceEvents(int64_t take_id, const std::vector<std::string>& kinds,
                               const std::vector<Event>& events, const std::string& command);
  Result<std::vector<Event>> EventsOf(int64_t take_id, uint32_t first = 0,
                                      uint32_t end = UINT32_MAX);

  Result<Relation> AddRelation(const Relation& relation);
  Result<std::vector<Relation>> RelationsOf(int64_t clip_id);

 private:
  Library& library_;
  std::string who_;
};

// The frame a relation is anchored at in `clip`, and the event there: `given` when it is >= 0
// (kInvalidInput "frame N is outside clip:ID [first, end)" when it is not in the clip; the event
// at that frame if there is one), else the clip's first event that is not a foot contact or lift,
// else its first frame. Shared by `mogra relate` and the annotator.
Result<std::pair<uint32_t, std::optional<int64_t>>> RelationEventFrame(ClipStore& store,
                                                                       const Clip& clip,
                                                                       int64_t given);

// "clip:12" or "12" → 12.
std::optional<int64_t> ParseClipRef(const std::string& text);

}  // namespace mogra
