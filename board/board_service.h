// The tactics board's engine (issue 14): diagrams checked by the same compiler as
// `mogra diagram check`, syntheses run on worker threads with progress and cancellation, the
// clip library, its tracks and the transition index kept loaded between runs, and each board's
// last result kept in memory for the next incremental run and for downloads.
//
// A board is one page's drawing (one browser tab): its runs are numbered; submitting a new
// diagram cancels the board's older run (queued or running) and restarts from the board's last
// result, as `mogra synth --from` does, unless asked to start from scratch. Boards are
// independent: each has its own run, and up to BoardOptions::workers runs go at once.
//
// Thread safety: every public member may be called from any thread (the HTTP server's). Runs
// happen on the service's own worker threads, never on the caller's. No HTTP here
// (annotate/server/board_routes.cpp is the front end).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/result.h"
#include "synth/diagram.h"
#include "synth/synthesis.h"

namespace mogra {

struct BoardOptions {
  std::string db_path;       // the database whose clips synthesis uses
  std::string grammar_path;  // grammars/basketball.mg
  // The run's settings, as `mogra synth --seed 1 --chains 2 --time-limit 10 --until-plausible`
  // (the identity of the downloads with that command depends on it).
  uint32_t chains = 2;
  double time_limit_s = 10.0;
  std::string character_take = kDefaultCharacterTake;
  uint32_t workers = 2;            // runs at once (each on `chains` threads)
  uint32_t max_boards = 16;        // least recently used idle boards are forgotten beyond this
  int worker_nice = 5;             // the runs' threads yield to the HTTP threads (nice value)
  bool load_in_background = true;  // start loading the clip library at Create (else at first use)
};

enum class RunState { kIdle, kQueued, kRunning, kDone, kCancelled, kFailed };
const char* RunStateName(RunState state);  // "idle", "queued", …

struct RunSettings {
  uint64_t seed = 1;
  // Restart from the board's last result, as `mogra synth --from` does, when there is one and it
  // was plausible (else the run starts from scratch).
  bool from_previous = true;
};

// A finished run: what the page shows and what every download is made of.
struct BoardResult {
  uint64_t run = 0;
  RunSettings settings;
  bool from_previous = false;  // it did restart from an earlier result
  bool cancelled = false;      // stopped by Cancel (the best scene so far)
  bool plausible = false;
  std::string diagram_text;  // as submitted
  Diagram diagram;
  SynthesisOutcome outcome;
  std::string scene_glb;  // SynthesisFileBytes("scene.glb"), rendered at once for the page
  // Seconds: queued (submit → a worker took it), the sampler (SamplerResult::total_seconds),
  // post-processing (with the bodies, the ball track and the measures), scene.glb, and
  // submit → scene.glb ready.
  double queue_s = 0, sampler_s = 0, post_s = 0, glb_s = 0, server_s = 0;
  std::chrono::system_clock::time_point finished;
};

// The latest run of a board, as it goes.
struct RunProgress {
  uint64_t run = 0;
  RunState state = RunState::kIdle;
  uint32_t iteration = 0, restarts = 0;
  double best_energy = 0, seconds = 0;
  bool plausible = false;
  bool from_previous = false;
  std::string error;  // kFailed
};

struct BoardSnapshot {
  std::string id;
  uint64_t version = 0;  // grows with every change (progress, state, result)
  RunProgress progress;
  std::shared_ptr<const BoardResult> result;  // the last finished run, or null
};

// What the library can do for the board.
struct BoardLibraryStatus {
  enum class State { kLoading, kReady, kUnusable } state = State::kLoading;
  std::string message;  // for people: what is there, or what to do
  size_t clips = 0;
  std::vector<std::string> terminals_missing;  // grammar terminals without a clip
  std::string character;                       // the character's take
  int64_t catalog_revision = -1;
};

// Compile check of a diagram text (the board's live validation).
struct DiagramCheck {
  bool readable = false;  // parsed as a diagram (else `reason` is the reader's message)
  bool feasible = false;
  std::string reason;  // why not readable / not feasible, in the CLI's words
  DiagramFault fault;
  Diagram diagram;
  SynthesisProblem problem;
};

class BoardService {
 public:
  static Result<std::unique_ptr<BoardService>> Create(const BoardOptions& options);
  ~BoardService();  // Shutdown, then joins the workers
  BoardService(const BoardService&) = delete;
  BoardService& operator=(const BoardService&) = delete;

  const Grammar& grammar() const;
  const BoardOptions& options() const;
  BoardLibraryStatus LibraryStatus() const;

  // ParseDiagram + CompileDiagram; `file` names the text in the reader's messages.
  DiagramCheck Check(const std::string& text, const std::string& file = "diagram.json") const;

  // A new board's id (16 hex digits). Forgets the least recently used idle board beyond
  // max_boards.
  std::string CreateBoard();
  bool HasBoard(const std::string& id) const;
  Status RemoveBoard(const std::string& id);

  // Queues a run of `text` on board `id`: kNotFound for an unknown board, kInvalidInput with the
  // reader's or the compiler's message for a bad diagram, kUnsupported once shut down. Cancels
  // the board's older run. Returns the run number. (A run on a database without a usable
  // library fails with LibraryStatus's message: the worker loads the library, never the caller.)
  // `check`, when given, receives the diagram's check (one compile serves the answer too).
  Result<uint64_t> Submit(const std::string& id, const std::string& text,
                          const RunSettings& settings, DiagramCheck* check = nullptr);
  // Cancels the board's queued or running run (a running one ends with the best scene so far).
  // Returns the run cancelled, 0 when there was none.
  Result<uint64_t> Cancel(const std::string& id);

  Result<BoardSnapshot> Snapshot(const std::string& id) const;
  // Waits until board `id` has a version above `version` (true), the timeout passes (false), or
  // the service shuts down (kUnsupported). kNotFound for an unknown board.
  Result<bool> WaitForChange(const std::string& id, uint64_t version,
                             std::chrono::milliseconds timeout) const;

  // Stops every run and wakes every waiter; later Submits fail. Idempotent.
  void Shutdown();

  struct Impl;

 private:
  explicit BoardService(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mogra
