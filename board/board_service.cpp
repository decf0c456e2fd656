// BoardService: boards, the run queue, the workers and the warm synthesis resources.
#include "board/board_service.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <random>
#include <thread>

#include "db/library.h"
#include "grammars/mg_reader.h"

namespace mogra {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Progress notifications are coalesced to this interval (state changes are not).
constexpr auto kProgressInterval = std::chrono::milliseconds(30);

struct Job {
  std::string board;
  uint64_t run = 0;
  RunSettings settings;
  std::string text;
  Diagram diagram;
  SynthesisProblem problem;
  std::string from_state;  // the previous result's state.json, when restarting from it
  Clock::time_point submitted;
  std::atomic<bool> cancel{false};
  std::atomic<bool> superseded{false};  // a newer submit cancelled it: its result is dropped
};

struct Board {
  uint64_t version = 0;
  uint64_t runs = 0;
  RunProgress progress;
  std::shared_ptr<const BoardResult> result;
  std::shared_ptr<Job> job;  // queued or running
  Clock::time_point touched;
  Clock::time_point notified;  // the last progress notification
};

}  // namespace

const char* RunStateName(RunState state) {
  switch (state) {
    case RunState::kIdle:
      return "idle";
    case RunState::kQueued:
      return "queued";
    case RunState::kRunning:
      return "running";
    case RunState::kDone:
      return "done";
    case RunState::kCancelled:
      return "cancelled";
    case RunState::kFailed:
      return "failed";
  }
  return "?";
}

struct BoardService::Impl {
  BoardOptions options;
  Grammar grammar;

  // The resources: loaded by one thread at a time (the Library connection is single-threaded);
  // runs hold a shared_ptr to the version they started with.
  mutable std::mutex resources_mutex;
  std::unique_ptr<Library> library;
  std::shared_ptr<const SynthesisResources> resources;
  BoardLibraryStatus status;  // guarded by `mutex`
  std::thread loader;

  mutable std::mutex mutex;  // boards, queue, status, stopping
  mutable std::condition_variable work_cv, change_cv;
  std::map<std::string, Board> boards;
  std::deque<std::shared_ptr<Job>> queue;
  bool stopping = false;
  std::vector<std::thread> workers;
  std::mt19937_64 id_rng{std::random_device{}()};

  Impl(BoardOptions o, Grammar g) : options(std::move(o)), grammar(std::move(g)) {}

  void Changed(Board& board) {
    ++board.version;
    change_cv.notify_all();
  }

  // Loads (or reloads, when the catalog moved) the resources. Returns them, or null with the
  // library status saying why.
  std::shared_ptr<const SynthesisResources> EnsureResources() {
    std::lock_guard resources_lock(resources_mutex);
    if (!library) {
      auto opened = Library::Open(options.db_path);
      if (!opened.ok()) return SetUnusable(opened.error().message, {}), nullptr;
      library = std::make_unique<Library>(std::move(opened.value()));
    }
    auto revision = library->CatalogRevision();
    if (!revision.ok()) return SetUnusable(revision.error().message, {}), nullptr;
    if (resources && resources->catalog_revision == revision.value()) return resources;
    {
      std::lock_guard lock(mutex);
      status.state = BoardLibraryStatus::State::kLoading;
      status.message = "loading the clip library and the transition index";
    }
    ClipLibraryOptions clip_options;
    clip_options.character_take = options.character_take;
    auto loaded = LoadSynthesisResources(*library, grammar, clip_options);
    if (!loaded.ok()) {
      // The character take may be missing from another database: let the library choose.
      clip_options.character_take.clear();
      loaded = LoadSynthesisResources(*library, grammar, clip_options);
    }
    if (!loaded.ok()) return SetUnusable(loaded.error().message, {}), nullptr;
    auto shared = std::make_shared<const SynthesisResources>(std::move(loaded.value()));
    std::vector<std::string> missing;
    for (SymbolId t = 0; t < grammar.terminal_count(); ++t) {
      if (t >= shared->library.clips_of_symbol.size() || shared->library.clips_of_symbol[t].empty())
        missing.push_back(grammar.symbol_name(t));
    }
    size_t full_clips = 0;
    for (const LibraryClip& clip : shared->library.clips) full_clips += clip.trimmed_from < 0;
    std::lock_guard lock(mutex);
    status.clips = full_clips;
    status.terminals_missing = missing;
    status.catalog_revision = shared->catalog_revision;
    status.character = clip_options.character_take;
    if (full_clips == 0 || missing.size() == grammar.terminal_count()) {
      status.state = BoardLibraryStatus::State::kUnusable;
      status.message = NoLibraryMessage("it has no confirmed clip of the grammar's terminals");
      return nullptr;
    }
    status.state = BoardLibraryStatus::State::kReady;
    status.message = std::to_string(full_clips) + " clips of " +
                     std::to_string(grammar.terminal_count() - missing.size()) + " of " +
                     std::to_string(grammar.terminal_count()) + " terminals";
    if (!missing.empty()) {
      std::string list;
      for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
      status.message += "; no clip of " + list +
                        " (diagrams that need them cannot be synthesised: run "
                        "scripts/build-library.sh for the curated library)";
    }
    resources = shared;
    return resources;
  }

  std::string NoLibraryMessage(const std::string& why) const {
    return "the database " + options.db_path + " has no usable clip library (" + why +
           "): build the curated basketball library with `scripts/build-library.sh "
           "basketball.mogra` and start `mogra --db basketball.mogra annotate`";
  }

  void SetUnusable(const std::string& why, std::vector<std::string> missing) {
    std::lock_guard lock(mutex);
    status.state = BoardLibraryStatus::State::kUnusable;
    status.message = NoLibraryMessage(why);
    status.terminals_missing = std::move(missing);
  }

  void Work() {
    // Lower priority for this thread and the sampler threads it starts (Linux: per thread,
    // inherited by new threads), so that the HTTP threads answer at once.
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), options.worker_nice);
    for (;;) {
      std::shared_ptr<Job> job;
      {
        std::unique_lock lock(mutex);
        work_cv.wait(lock, [&] { return stopping || !queue.empty(); });
        if (stopping) return;
        job = queue.front();
        queue.pop_front();
        auto it = boards.find(job->board);
        if (it == boards.end() || it->second.job != job) continue;  // superseded or removed
        it->second.progress.state = RunState::kRunning;
        Changed(it->second);
      }
      try {
        Run(*job);
      } catch (const std::exception& e) {  // a bug, but never a dead server
        Fail(*job, std::string("internal error: ") + e.what());
      }
    }
  }

  void Fail(const Job& job, const std::string& error) {
    std::lock_guard lock(mutex);
    auto it = boards.find(job.board);
    if (it == boards.end() || it->second.progress.run != job.run) return;
    if (it->second.job.get() == &job) it->second.job.reset();
    it->second.progress.state = RunState::kFailed;
    it->second.progress.error = error;
    Changed(it->second);
  }

  void Run(Job& job) {
    const double queue_s = Seconds(job.submitted);
    auto warm = EnsureResources();
    auto result = std::make_shared<BoardResult>();
    std::string error;
    if (!warm) {
      std::lock_guard lock(mutex);
      error = status.message;
    } else {
      SynthesisRunOptions run;
      // As `mogra synth --seed S --chains C --time-limit T --until-plausible` (cli/cmd_synth.cpp).
      run.sampler.seed = job.settings.seed;
      run.sampler.chains = options.chains;
      run.sampler.outer_iterations = 20000;
      run.sampler.inner_iterations = 40;
      run.sampler.time_limit_s = options.time_limit_s;
      run.sampler.StopWhenPlausible();
      run.sampler.cancel = &job.cancel;
      run.from_state = job.from_state;
      run.sampler.progress = [this, &job](const SamplerProgress& p) {
        std::lock_guard lock(mutex);
        auto it = boards.find(job.board);
        if (it == boards.end() || it->second.progress.run != job.run) return;
        Board& board = it->second;
        board.progress.iteration = p.iteration;
        board.progress.restarts = p.restarts;
        board.progress.best_energy = p.best_energy;
        board.progress.plausible = p.plausible;
        board.progress.seconds = p.seconds;
        const auto now = Clock::now();
        if (now - board.notified >= kProgressInterval) {
          board.notified = now;
          Changed(board);
        }
      };
      auto outcome = RunSynthesis(*warm, grammar, job.problem, run);
      if (!outcome.ok()) {
        error = outcome.error().message;
      } else {
        result->outcome = std::move(outcome.value());
        result->outcome.diagram_marks = DiagramMarks(job.diagram);
        const auto glb_start = Clock::now();
        auto glb = SynthesisFileBytes("scene.glb", grammar, result->outcome);
        if (!glb.ok()) {
          error = glb.error().message;
        } else {
          result->scene_glb = std::move(glb.value());
          result->glb_s = Seconds(glb_start);
        }
      }
    }
    if (!error.empty()) {
      if (!job.superseded.load()) Fail(job, error);
      return;
    }
    std::lock_guard lock(mutex);
    auto it = boards.find(job.board);
    if (it == boards.end() || it->second.progress.run != job.run) return;
    Board& board = it->second;
    if (it->second.job.get() == &job) board.job.reset();
    if (job.superseded.load()) return;
    const SamplerResult& r = result->outcome.result;
    result->run = job.run;
    result->settings = job.settings;
    result->from_previous = !job.from_state.empty();
    result->cancelled = r.cancelled;
    result->plausible = r.plausible_seconds >= 0;
    result->diagram_text = std::move(job.text);
    result->diagram = std::move(job.diagram);
    result->queue_s = queue_s;
    result->sampler_s = r.total_seconds;
    result->post_s = result->outcome.seconds_post + result->outcome.seconds_ball;
    result->server_s = Seconds(job.submitted);
    result->finished = std::chrono::system_clock::now();
    board.result = std::move(result);
    board.progress.state = r.cancelled ? RunState::kCancelled : RunState::kDone;
    board.progress.plausible = board.result->plausible;
    board.progress.iteration = r.iterations;
    board.progress.restarts = r.restarts;
    board.progress.best_energy = r.final_terms.total();
    board.progress.seconds = r.total_seconds;
    Changed(board);
  }

  void Forget() {  // beyond max_boards: the least recently used board without a run
    while (boards.size() > options.max_boards) {
      auto oldest = boards.end();
      for (auto it = boards.begin(); it != boards.end(); ++it) {
        if (it->second.job) continue;
        if (oldest == boards.end() || it->second.touched < oldest->second.touched) oldest = it;
      }
      if (oldest == boards.end()) return;
      boards.erase(oldest);
    }
  }
};

BoardService::BoardService(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

BoardService::~BoardService() {
  Shutdown();
  for (std::thread& t : impl_->workers) t.join();
  if (impl_->loader.joinable()) impl_->loader.join();
}

Result<std::unique_ptr<BoardService>> BoardService::Create(const BoardOptions& options) {
  auto grammar = LoadGrammar(options.grammar_path);
  if (!grammar.ok()) return grammar.error();
  auto impl = std::make_unique<Impl>(options, std::move(grammar.value()));
  impl->options.workers = std::max<uint32_t>(1, options.workers);
  impl->options.chains = std::max<uint32_t>(1, options.chains);
  impl->options.max_boards = std::max<uint32_t>(1, options.max_boards);
  std::unique_ptr<BoardService> service(new BoardService(std::move(impl)));
  Impl* raw = service->impl_.get();
  for (uint32_t w = 0; w < raw->options.workers; ++w)
    raw->workers.emplace_back([raw] { raw->Work(); });
  if (options.load_in_background) raw->loader = std::thread([raw] { raw->EnsureResources(); });
  return service;
}

const Grammar& BoardService::grammar() const {
  return impl_->grammar;
}
const BoardOptions& BoardService::options() const {
  return impl_->options;
}

BoardLibraryStatus BoardService::LibraryStatus() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->status;
}

DiagramCheck BoardService::Check(const std::string& text, const std::string& file) const {
  DiagramCheck check;
  auto diagram = ParseDiagram(text, file);
  if (!diagram.ok()) {
    check.reason = diagram.error().message;
    return check;
  }
  check.readable = true;
  check.diagram = std::move(diagram.value());
  auto problem = CompileDiagram(check.diagram, impl_->grammar, &check.fault);
  if (!problem.ok()) {
    check.reason = problem.error().message;
    return check;
  }
  check.feasible = true;
  check.problem = std::move(problem.value());
  return check;
}

std::string BoardService::CreateBoard() {
  std::lock_guard lock(impl_->mutex);
  std::string id;
  do {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(impl_->id_rng()));
    id = text;
  } while (impl_->boards.count(id));
  Board& board = impl_->boards[id];
  board.touched = Clock::now();
  impl_->Forget();
  return id;
}

bool BoardService::HasBoard(const std::string& id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->boards.count(id) > 0;
}

Status BoardService::RemoveBoard(const std::string& id) {
  std::lock_guard lock(impl_->mutex);
  auto it = impl_->boards.find(id);
  if (it == impl_->boards.end()) return MakeError(ErrorCode::kNotFound, "no board " + id);
  if (it->second.job) {
    it->second.job->superseded = true;
    it->second.job->cancel = true;
  }
  impl_->boards.erase(it);
  impl_->change_cv.notify_all();
  return Status::Ok();
}

Result<uint64_t> BoardService::Submit(const std::string& id, const std::string& text,
                                      const RunSettings& settings, DiagramCheck* check_out) {
  DiagramCheck check = Check(text);
  if (check_out) *check_out = check;
  if (!check.feasible) {
    return MakeError(ErrorCode::kInvalidInput,
                     check.readable ? "infeasible: " + check.reason : check.reason);
  }
  auto job = std::make_shared<Job>();
  job->board = id;
  job->settings = settings;
  job->text = text;
  job->diagram = std::move(check.diagram);
  job->problem = std::move(check.problem);
  job->submitted = Clock::now();
  std::lock_guard lock(impl_->mutex);
  if (impl_->stopping) return MakeError(ErrorCode::kUnsupported, "the server is stopping");
  auto it = impl_->boards.find(id);
  if (it == impl_->boards.end()) return MakeError(ErrorCode::kNotFound, "no board " + id);
  Board& board = it->second;
  board.touched = job->submitted;
  if (board.job) {  // a newer edit cancels the older run
    board.job->superseded = true;
    board.job->cancel = true;
  }
  // Restart from the last scene only when it was plausible: the sampler's restarts return to the
  // scene it started from, so an implausible one would trap every restart of the new run too
  // (Passing Drills under load: 8 of 8 edits implausible after 10 s, against 8 of 8 plausible).
  if (settings.from_previous && board.result && board.result->plausible) {
    auto state = SynthesisFileBytes("state.json", impl_->grammar, board.result->outcome);
    if (state.ok()) job->from_state = std::move(state.value());
  }
  job->run = ++board.runs;
  board.job = job;
  board.progress = RunProgress{};
  board.progress.run = job->run;
  board.progress.state = RunState::kQueued;
  board.progress.from_previous = !job->from_state.empty();
  impl_->queue.push_back(job);
  impl_->Changed(board);
  impl_->work_cv.notify_one();
  return job->run;
}

Result<uint64_t> BoardService::Cancel(const std::string& id) {
  std::lock_guard lock(impl_->mutex);
  auto it = impl_->boards.find(id);
  if (it == impl_->boards.end()) return MakeError(ErrorCode::kNotFound, "no board " + id);
  Board& board = it->second;
  board.touched = Clock::now();
  if (!board.job) return uint64_t{0};
  const uint64_t run = board.job->run;
  board.job->cancel = true;
  if (board.progress.state == RunState::kQueued) {  // never started: nothing to show
    board.job->superseded = true;
    board.job.reset();
    board.progress.state = RunState::kCancelled;
    impl_->Changed(board);
  }
  return run;
}

Result<BoardSnapshot> BoardService::Snapshot(const std::string& id) const {
  std::lock_guard lock(impl_->mutex);
  auto it = impl_->boards.find(id);
  if (it == impl_->boards.end()) return MakeError(ErrorCode::kNotFound, "no board " + id);
  it->second.touched = Clock::now();
  return BoardSnapshot{id, it->second.version, it->second.progress, it->second.result};
}

Result<bool> BoardService::WaitForChange(const std::string& id, uint64_t version,
                                         std::chrono::milliseconds timeout) const {
  std::unique_lock lock(impl_->mutex);
  bool missing = false;
  const bool changed = impl_->change_cv.wait_for(lock, timeout, [&] {
    if (impl_->stopping) return true;
    auto it = impl_->boards.find(id);
    missing = it == impl_->boards.end();
    return missing || it->second.version > version;
  });
  if (impl_->stopping) return MakeError(ErrorCode::kUnsupported, "the server is stopping");
  if (missing) return MakeError(ErrorCode::kNotFound, "no board " + id);
  return changed;
}

void BoardService::Shutdown() {
  std::lock_guard lock(impl_->mutex);
  if (impl_->stopping) return;
  impl_->stopping = true;
  for (auto& [id, board] : impl_->boards) {
    if (board.job) {
      board.job->superseded = true;
      board.job->cancel = true;
    }
  }
  impl_->queue.clear();
  impl_->work_cv.notify_all();
  impl_->change_cv.notify_all();
}

}  // namespace mogra
