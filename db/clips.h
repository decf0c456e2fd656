// Clips, keyframe events and reciprocal relations: the labelling layer over takes.
//
// A clip is frames [first, end) of a take with a terminal symbol, a status (proposed or
// confirmed), an optional confidence in [0, 1], a performer and free tags. Clips never touch the
// take's data. Events belong to a take frame ((take, frame, kind)), so they survive splits,
// merges and trims; a clip's events are those inside its range.
//
// Clips live on label tracks: the default track (what every command uses unless told otherwise) or
// an annotator's own track (`--track bob`), so two people label the same takes without editing
// each other's clips. A ClipStore works on one track: Find and ConfirmAbove see only its clips, new
// clips go on it, and an edit of a clip of another track is refused. Symbols is the vocabulary of
// every track (a second annotator's palette offers the symbols the first one used). Events belong
// to the take and are shared by every track; a relation links two clips of one track.
//
// Every mutating call is one transaction and one batch of the annotation log (who = the
// ClipStore's author), or part of an open Command. A call that changes nothing writes nothing:
// no batch, no row version bump. Edits of an existing clip take the row_version the caller last saw
// (`expected_version`); when someone else changed the clip meanwhile the edit fails with
// kConflict and changes nothing. std::nullopt means "the current version" (a single CLI
// command that reads and writes in one transaction).
#pragma once

#include <cstdint>
#include <memory>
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
  std::optional<std::string> performer;       // the clip's own, when it has one
  std::optional<std::string> take_performer;  // its take's (`import --performer`)
  std::vector<std::string> tags;
  std::optional<std::string> origin;     // segmenter or person that made it
  std::optional<std::string> annotator;  // its label track's owner; nullopt: the default track
  int64_t row_version = 1;
  std::string created_at, updated_at;
  uint32_t frames() const { return end - first; }
  // Who performs it: the clip's own performer, else its take's. `query --performer` matches this.
  const std::optional<std::string>& Performer() const {
    return performer ? performer : take_performer;
  }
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
  std::optional<std::string> symbol, status, has_event, related;
  std::optional<std::string> performer;  // the clip's performer, else its take's
  std::optional<int64_t> take_id;
  std::optional<uint32_t> min_frames, max_frames;
};

// A clip and the row version the caller last saw (nullopt: whatever it is now).
struct ClipAtVersion {
  int64_t id = 0;
  std::optional<int64_t> version;
};

struct ConfirmResult {
  std::vector<Clip> clips;     // every clip asked for, as it is now, in the order asked
  size_t newly_confirmed = 0;  // were proposed and are confirmed now
  // The others were confirmed already and are untouched (same row version, nothing logged).
  size_t already_confirmed() const { return clips.size() - newly_confirmed; }
};

struct Event {
  int64_t id = 0;
  int64_t take_id = 0;
  uint32_t frame = 0;
  std::string kind;
  std::optional<std::string> origin;
  int64_t row_version = 1;
};

struct EventQuery {
  std::optional<int64_t> take_id;
  std::optional<std::string> kind;
  uint32_t first = 0, end = UINT32_MAX;  // take frames [first, end)
};

// A change of one event: a new kind and/or a new frame.
struct EventEdit {
  std::optional<std::string> kind;
  std::optional<uint32_t> frame;
};

struct Relation {
  int64_t id = 0;
  std::string kind;  // "pass->catch", …
  int64_t clip_a = 0, clip_b = 0;
  std::optional<int64_t> event_a, event_b;
  // The take frames the relation is measured at (A's and B's events). When not given, AddRelation
  // takes them from event_a / event_b.
  std::optional<uint32_t> frame_a, frame_b;
  double dt = 0.0;                                     // seconds, t(event_b) - t(event_a)
  double rel_x = 0.0, rel_z = 0.0, rel_heading = 0.0;  // B in A's root frame: metres, radians
};

// How a segmenter's (or a label track's) clips meet the proposals already in a take.
enum class SegmentMode {
  // An earlier proposal goes only when the new clips that were added cover every one of its
  // frames; the others stay, so no frame that had a proposal is left without one.
  kKeepUncovered,
  // Every earlier proposal of the take goes (`--replace`), even where the new method proposes
  // nothing.
  kReplace,
};

struct SegmentResult {
  size_t removed_proposed = 0;  // earlier proposals replaced by the new clips
  size_t kept_proposed = 0;     // earlier proposals kept: the new clips do not cover them
  size_t added = 0;
  size_t updated = 0;              // an earlier proposal with the same range and symbol, updated
  size_t unchanged = 0;            // identical to a clip already there: nothing to do
  size_t kept_confirmed = 0;       // confirmed clips left alone
  size_t skipped_overlapping = 0;  // new clips that would overlap a confirmed one

  // Totals over several takes.
  SegmentResult& operator+=(const SegmentResult& o) {
    removed_proposed += o.removed_proposed;
    kept_proposed += o.kept_proposed;
    added += o.added;
    updated += o.updated;
    unchanged += o.unchanged;
    kept_confirmed += o.kept_confirmed;
    skipped_overlapping += o.skipped_overlapping;
    return *this;
  }
};

// The name people use for the default track ("default"), and the track a name means: "" and
// "default" are the default track (nullopt), any other one word is that annotator's track.
inline constexpr const char* kDefaultTrack = "default";
Result<std::optional<std::string>> ParseTrack(const std::string& name);
// "default" or the annotator's name.
std::string TrackName(const std::optional<std::string>& track);

class ClipStore {
 public:
  // `track`: the label track this store reads and writes (nullopt: the default track).
  ClipStore(Library& library, std::string who, std::optional<std::string> track = std::nullopt);
  ~ClipStore();
  ClipStore(ClipStore&&) noexcept;
  ClipStore(const ClipStore&) = delete;
  ClipStore& operator=(const ClipStore&) = delete;
  ClipStore& operator=(ClipStore&&) = delete;

  Library& library() { return library_; }
  const std::string& who() const { return who_; }
  const std::optional<std::string>& track() const { return track_; }

  // One user command made of several calls (`segment --all` over many takes): until Commit, the
  // mutating calls of this store join one transaction and one batch of the annotation log, so one
  // undo reverts the whole command. Each call stays atomic inside it (a savepoint): a call that
  // fails leaves nothing behind and the command can go on. Destroying an uncommitted Command
  // rolls all of it back. A command that changed nothing leaves no batch. The store must not be
  // moved while a Command is open (the Command points at it).
  class Command {
   public:
    Command(Command&& other) noexcept;
    Command(const Command&) = delete;
    Command& operator=(const Command&) = delete;
    Command& operator=(Command&&) = delete;
    ~Command();
    Status Commit();

   private:
    friend class ClipStore;
    explicit Command(ClipStore* store) : store_(store) {}
    ClipStore* store_;
  };
  Result<Command> BeginCommand(const std::string& command);

  Result<Clip> Get(int64_t clip_id);
  Result<std::vector<Clip>> Find(const ClipQuery& query);
  // Every symbol used by a clip of any track, with how many clips carry it (all / confirmed), by
  // symbol.
  struct SymbolUse {
    std::string symbol;
    size_t clips = 0, confirmed = 0;
  };
  Result<std::vector<SymbolUse>> Symbols();

  Result<Clip> Add(const NewClip& clip);
  // Symbol (and status when `confirm`); confidence is cleared: a person chose it. Setting what
  // is already there (same symbol, status, no confidence) changes nothing: same version, no batch.
  Result<Clip> Label(int64_t clip_id, const std::string& symbol, bool confirm,
                     std::optional<int64_t> expected_version = std::nullopt);
  // The one confirm rule (CLI, annotator, bulk accept): a proposed clip becomes confirmed (row
  // version + 1, logged); a clip that is confirmed already is left exactly as it is. A stale
  // version is a conflict either way. All clips or none: an unknown clip or a conflict changes
  // nothing. One batch ("confirm clip:5" or "confirm N clips").
  Result<ConfirmResult> Confirm(const std::vector<ClipAtVersion>& clips);
  Result<ConfirmResult> ConfirmAbove(double confidence);
  // Machine proposals (label propagation): symbol and confidence of proposed clips, in one batch.
  // Confirmed clips are left alone; returns how many clips changed.
  struct Proposal {
    int64_t clip_id = 0;
    std::string symbol;
    double confidence = 0.0;
  };
  Result<size_t> ApplyProposals(const std::vector<Proposal>& proposals, const std::string& command);
  // [first, frame) keeps the id; [frame, end) is a new clip with the same labels.
  Result<std::pair<Clip, Clip>> Split(int64_t clip_id, uint32_t frame,
                                      std::optional<int64_t> expected_version = std::nullopt);
  // Adjacent or overlapping clips of one take and one symbol become one (a's id).
  Result<Clip> Merge(int64_t clip_a, int64_t clip_b);
  Result<Clip> Trim(int64_t clip_id, uint32_t first, uint32_t end,
                    std::optional<int64_t> expected_version = std::nullopt);
  Status Remove(int64_t clip_id, std::optional<int64_t> expected_version = std::nullopt);

  // A segmenter's (or label track's) clips for one take. Confirmed clips are never touched, and
  // new clips overlapping one are skipped. A new clip with the range and symbol of a clip already
  // there updates that proposal in place (status, confidence, performer, tags; the origin stays)
  // or, when identical, changes nothing, so applying the same clips twice is a no-op. Earlier
  // proposals go as `mode` says.
  Result<SegmentResult> ReplaceProposed(int64_t take_id, const std::vector<NewClip>& clips,
                                        const std::string& command,
                                        SegmentMode mode = SegmentMode::kKeepUncovered);

  // ---- events (db/events.cpp) ----
  // kAlreadyExists when the take has an event of that kind at that frame; kInvalidInput
  // "frame 9999 is past the end of take:1 (528 frames)".
  Result<Event> AddEvent(int64_t take_id, uint32_t frame, const std::string& kind,
                         const std::optional<std::string>& origin = std::nullopt);
  Result<Event> GetEvent(int64_t event_id);
  Result<std::vector<Event>> FindEvents(const EventQuery& query);
  Result<std::vector<Event>> EventsOf(int64_t take_id, uint32_t first = 0,
                                      uint32_t end = UINT32_MAX);
  // Renames and/or moves an event (row version + 1). An event that anchors a relation cannot
  // move: the relation's dt and pose were measured at its frame.
  Result<Event> EditEvent(int64_t event_id, const EventEdit& edit,
                          std::optional<int64_t> expected_version = std::nullopt);
  // Removes an event; relations anchored at it keep their frame and lose the link (logged).
  Status RemoveEvent(int64_t event_id, std::optional<int64_t> expected_version = std::nullopt);
  // Replaces the take's events of these kinds (e.g. contact_left/contact_right from detection);
  // returns how many events the take has of those kinds now. Events already there (same frame
  // and kind) are kept as they are, so re-detection changes only what differs.
  Result<size_t> ReplaceEvents(int64_t take_id, const std::vector<std::string>& kinds,
                               const std::vector<Event>& events, const std::string& command);

  // ---- relations (db/relations.cpp) ----
  // kInvalidInput for a clip related to itself, or for clips of two takes that do not share a
  // session (only takes captured together are on one clock); kNotFound for a clip or event that
  // does not exist; kAlreadyExists when the two clips already have a relation of this kind.
  Result<Relation> AddRelation(const Relation& relation);
  Result<Relation> GetRelation(int64_t relation_id);
  Result<std::vector<Relation>> RelationsOf(int64_t clip_id);
  Status RemoveRelation(int64_t relation_id);

 private:
  friend class ClipEdit;
  struct OpenCommand;
  Library& library_;
  std::string who_;
  std::optional<std::string> track_;
  std::unique_ptr<OpenCommand> command_;  // while a Command is open
};

// The frame a relation is anchored at in `clip`, and the event there: `given` when it is >= 0
// (kInvalidInput "frame N is outside clip:ID [first, end)" when it is not in the clip; the event
// at that frame if there is one), else the clip's first event that is not a foot contact or lift,
// else its first frame. Shared by `mogra relate` and the annotator.
Result<std::pair<uint32_t, std::optional<int64_t>>> RelationEventFrame(ClipStore& store,
                                                                       const Clip& clip,
                                                                       int64_t given);

// The session rule of relations: frames of two takes are on one clock only when the takes were
// captured together, so a relation links clips of one take, or of two takes of one session (a
// pass measured across two unrelated recordings would store a meaningless dt and pose).
// kInvalidInput "clips of different takes must belong to one session: …" otherwise. AddRelation
// applies it; RelateClips checks it before it loads any motion.
Status CheckRelationTakes(Library& library, const Clip& a, const Clip& b);

// Label tracks in use: each with its clips, confirmed clips and takes (the default track first,
// then by name). The default track is listed even when it has no clip.
struct TrackUse {
  std::optional<std::string> annotator;
  size_t clips = 0, confirmed = 0, takes = 0;
};
Result<std::vector<TrackUse>> ListTracks(Library& library);

// Whether any clip of the library's default track has a symbol (the transition index is then
// expected to exist).
Result<bool> HasLabelledClips(Library& library);

// "clip:12" or "12" → 12.
std::optional<int64_t> ParseClipRef(const std::string& text);

}  // namespace mogra
