// mogra_bench_import: import throughput on the real sample corpus.
//
// Measures, with std::chrono and no timing assertions:
//   * parse only (ParseBvh on pre-read buffers), 1 thread and N threads on disjoint file shares;
//   * parse + BuildTakes (unit detection and scaling), 1 and N threads;
//   * a single-threaded stage breakdown of what ImportFiles does per file, each stage run over
//     the whole corpus on its own (read, SHA-256 of the source, parse, build, skeleton JSON,
//     SHA-256 of the data, EXR encode at several zip levels, writing the EXRs durably);
//   * the end-to-end import (Library::Create in a temp dir + ImportFiles), jobs = 1 and N,
//     with the size of the resulting database against the BVH text.
// Every rate is relative to the BVH bytes (MB = 10^6 bytes), so the stages compare directly.
// Wall time gives the rates; process CPU time is reported beside it, since other programs on
// the machine inflate wall time but not CPU time.
//
// Exit codes: 0 measured, 1 error (including "nothing was measured"), 2 bad usage,
// 77 the corpus is missing (CTest reports the smoke test as skipped).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/bench_support.h"
#include "core/file_io.h"
#include "db/import.h"
#include "db/library.h"
#include "db/sha256.h"
#include "db/skeleton_json.h"
#include "db/take_store.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"

#ifndef MOGRA_BENCH_BUILD_TYPE
#define MOGRA_BENCH_BUILD_TYPE "unknown"
#endif
namespace mogra::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kMega = 1e6;
#ifdef __clang__
constexpr const char* kCompiler = "clang " __clang_version__;
#else
constexpr const char* kCompiler = "GCC " __VERSION__;
#endif

// ---------------------------------------------------------------------------------------------
// Options, machine, corpus

struct Options {
  std::string samples;  // corpus root
  std::string temp;     // where libraries and temp EXR files are written
  int reps = 5;
  unsigned jobs = 0;     // 0 → hardware_concurrency
  int scale_copies = 1;  // parse-only works on this many in-memory copies of the corpus
  bool json = false;
};

int ParseOptions(int argc, char** argv, Options& options) {
  CLI::App app{"mogra import throughput benchmark (real corpus, no timing asserts)"};
  options.samples = SampleCorpus(MOGRA_BENCH_SOURCE_DIR);
  options.temp = fs::temp_directory_path().string();
  app.add_option("--samples", options.samples, "BVH corpus directory ($MOGRA_SAMPLES)");
  app.add_option("--reps", options.reps, "repetitions per configuration")
      ->check(CLI::Range(1, 1000));
  app.add_option("--jobs", options.jobs, "threads for the parallel runs (0 = all cores)");
  app.add_option("--scale-copies", options.scale_copies,
                 "parse-only on K in-memory copies of the corpus (synthetic)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--tmp", options.temp, "directory for the temporary libraries");
  app.add_flag("--json", options.json, "print JSON instead of the table");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? -1 : 2;
  }
  return 0;
}

unsigned Cores() {
  return std::max(1u, std::thread::hardware_concurrency());
}

struct Machine {
  std::string cpu_model = "unknown";
  unsigned cores = 1;
  std::string build_type = MOGRA_BENCH_BUILD_TYPE;
  bool asserts = true;
  std::string compiler = kCompiler;
  std::string date;
  std::string load_before, load_after;  // /proc/loadavg: other work on the machine skews results
};

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  return text;
}

Machine DescribeMachine() {
  Machine machine;
  machine.cores = Cores();
#ifdef NDEBUG
  machine.asserts = false;
#endif
  machine.date = UtcNow();
  machine.load_before = LoadAverage();
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const size_t colon = line.find(':');
    if (colon != std::string::npos) {
      machine.cpu_model = line.substr(line.find_first_not_of(' ', colon + 1));
    }
    break;
  }
  return machine;
}

struct SourceFile {
  std::string path;
  std::string text;
  uint64_t frames = 0;
};

struct Corpus {
  std::string root;
  std::vector<SourceFile> files;  // every file that parses and builds
  std::vector<std::string> rejected;
  uint64_t bytes = 0;
  uint64_t frames = 0;
};

std::vector<std::string> ListBvh(const std::string& root) {
  auto files = ExpandImportInputs({root});  // the importer's own expansion: *.bvh, sorted
  return files ? *files : std::vector<std::string>{};
}

// Reads and validates one file; failures are kept out of every measurement.
void AddFile(const std::string& path, Corpus& corpus) {
  auto text = ReadWholeFile(path);
  if (!text) return corpus.rejected.push_back(text.error().message);
  auto raw = ParseBvh(*text, path);
  if (!raw) return corpus.rejected.push_back(raw.error().message);
  auto takes = BuildTakes(*raw, fs::path(path).stem().string());
  if (!takes) return corpus.rejected.push_back(path + ": " + takes.error().message);
  corpus.bytes += text->size();
  corpus.frames += raw->frame_count;
  corpus.files.push_back({path, std::move(*text), raw->frame_count});
}

Corpus LoadCorpus(const std::string& root) {
  Corpus corpus;
  corpus.root = root;
  for (const std::string& path : ListBvh(root)) AddFile(path, corpus);
  return corpus;
}

// ---------------------------------------------------------------------------------------------
// Timing

struct Spread {
  double median = 0.0, min = 0.0, max = 0.0;  // seconds per repetition
};

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Spread Summarize(std::vector<double> seconds) {
  std::sort(seconds.begin(), seconds.end());
  const size_t n = seconds.size();
  const double median = n % 2 ? seconds[n / 2] : (seconds[n / 2 - 1] + seconds[n / 2]) / 2;
  return {median, seconds.front(), seconds.back()};
}

// CPU seconds of the whole process (all threads): unlike wall time, not inflated when other
// programs compete for the cores, and it shows work added by threading (locks, allocators).
double ProcessCpuSeconds() {
  timespec now{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return now.tv_sec + now.tv_nsec * 1e-9;
}

struct Stopwatch {
  Clock::time_point wall = Clock::now();
  double cpu = ProcessCpuSeconds();
  double WallSeconds() const { return SecondsSince(wall); }
  double CpuSeconds() const { return ProcessCpuSeconds() - cpu; }
};

struct Timing {
  Spread wall;
  double cpu = 0.0;  // median CPU seconds per repetition
};

// Runs `body` `reps` times; `setup` (untimed) runs before each repetition.
Timing Time(int reps, const std::function<void()>& body, const std::function<void()>& setup = {}) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < reps; ++r) {
    if (setup) setup();
    const Stopwatch watch;
    body();
    wall.push_back(watch.WallSeconds());
    cpu.push_back(watch.CpuSeconds());
  }
  return {Summarize(wall), Summarize(cpu).median};
}

// One row of results: `bytes` BVH bytes and `frames` frames processed per repetition.
struct Measurement {
  std::string section;  // "throughput", "stage" or "import"
  std::string name;
  unsigned threads = 1;
  bool synthetic = false;
  uint64_t bytes = 0;
  uint64_t frames = 0;
  Spread seconds;
  double cpu_seconds = 0.0;
  bool in_import = false;  // stages: one ImportFiles runs (the others are for comparison)

  void Set(const Timing& timing) {
    seconds = timing.wall;
    cpu_seconds = timing.cpu;
  }
  double Mbps() const { return bytes / seconds.median / kMega; }
  double MbpsLow() const { return bytes / seconds.max / kMega; }
  double MbpsHigh() const { return bytes / seconds.min / kMega; }
  double FramesPerSecond() const { return frames / seconds.median; }
  double MbpsPerCore() const { return Mbps() / threads; }
  double MbpsPerCpuSecond() const { return bytes / cpu_seconds / kMega; }
};

// ---------------------------------------------------------------------------------------------
// Parse-only and parse + build, on 1 or N threads

struct Input {
  std::string_view text;
  std::string_view name;
};

struct Workload {
  std::vector<std::string> copies;  // extra in-memory copies (synthetic runs only)
  std::vector<Input> inputs;
  uint64_t bytes = 0;
  uint64_t frames = 0;
};

Workload MakeWorkload(const Corpus& corpus, int copies) {
  Workload work;
  work.copies.reserve(corpus.files.size() * (copies - 1));
  for (int k = 0; k < copies; ++k) {
    for (const SourceFile& file : corpus.files) {
      if (k > 0) work.copies.push_back(file.text);  // a real copy, at its own address
      const std::string& text = k > 0 ? work.copies.back() : file.text;
      work.inputs.push_back({text, file.path});
      work.bytes += text.size();
      work.frames += file.frames;
    }
  }
  return work;
}

// Splits inputs into `parts` disjoint shares of nearly equal bytes (largest file first, each to
// the lightest share), so one big file does not leave the other threads idle.
std::vector<std::vector<Input>> Partition(const std::vector<Input>& inputs, unsigned parts) {
  std::vector<Input> sorted = inputs;
  std::sort(sorted.begin(), sorted.end(),
            [](const Input& a, const Input& b) { return a.text.size() > b.text.size(); });
  std::vector<std::vector<Input>> shares(parts);
  std::vector<uint64_t> load(parts, 0);
  for (const Input& input : sorted) {
    const size_t lightest = std::min_element(load.begin(), load.end()) - load.begin();
    shares[lightest].push_back(input);
    load[lightest] += input.text.size();
  }
  return shares;
}

uint64_t ParseShare(const std::vector<Input>& share) {
  uint64_t frames = 0;
  for (const Input& input : share) {
    auto raw = ParseBvh(input.text, input.name);
    if (raw) frames += raw->frame_count;
  }
  return frames;
}

uint64_t ParseBuildShare(const std::vector<Input>& share) {
  uint64_t frames = 0;
  for (const Input& input : share) {
    auto raw = ParseBvh(input.text, input.name);
    if (!raw) continue;
    const uint32_t raw_frames = raw->frame_count;
    auto takes = BuildTakes(std::move(*raw), fs::path(input.name).stem().string());
    if (takes) frames += raw_frames;
  }
  return frames;
}

using ShareFn = uint64_t (*)(const std::vector<Input>&);

// Runs `fn` on every share in its own thread (one share: the calling thread); total frames.
uint64_t RunShares(const std::vector<std::vector<Input>>& shares, ShareFn fn) {
  if (shares.size() == 1) return fn(shares[0]);
  std::vector<uint64_t> frames(shares.size(), 0);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < shares.size(); ++t) {
    threads.emplace_back([&, t] { frames[t] = fn(shares[t]); });
  }
  for (std::thread& thread : threads) thread.join();
  uint64_t total = 0;
  for (uint64_t f : frames) total += f;
  return total;
}

Measurement MeasureShares(const std::string& name, const Workload& work, unsigned threads, int reps,
                          ShareFn fn) {
  const auto shares = Partition(work.inputs, threads);
  uint64_t frames = 0;
  Measurement m{"throughput", name, threads, !work.copies.empty(), work.bytes, 0, {}};
  m.Set(Time(reps, [&] { frames = RunShares(shares, fn); }));
  m.frames = frames;
  if (frames != work.frames) std::cerr << "warning: " << name << " saw " << frames << " frames\n";
  return m;
}

// ---------------------------------------------------------------------------------------------
// Stage breakdown (single thread): each stage over the whole corpus, fed by the previous one

struct StageData {
  std::vector<std::string> source_sha;
  std::vector<RawBvh> raws;           // until the takes are built
  std::vector<RawBvh> raws_to_build;  // a fresh copy for each timed "build takes"
  std::vector<Take> takes;            // all takes of all files, in file order
  std::vector<size_t> take_file;      // index of each take's file
  std::vector<TakeFileHeader> headers;
  std::vector<std::string> exrs;  // encoded at the default level
};

// Every stage is timed the way a worker runs it: file by file, each output dropped before the
// next file (holding the whole corpus' outputs would mostly measure page faults on fresh
// memory). After the timed repetitions, one untimed pass keeps the outputs for the next stage.
class StageRunner {
 public:
  StageRunner(const Corpus& corpus, const Options& options) : corpus_(corpus), options_(options) {}

  std::vector<Measurement> Run() {
    RunCpuStages();
    RunEncodeStages();
    RunWriteStages();
    return std::move(results_);
  }
  // The takes' channel values as raw floats: what EXR compression works on.
  uint64_t FloatBytes() const {
    uint64_t total = 0;
    for (const Take& take : data_.takes) total += take.motion.values().size_bytes();
    return total;
  }
  // EXR bytes produced by each encoding measured (for the size table).
  std::vector<std::pair<std::string, uint64_t>> ExrSizes() const {
    return {exr_bytes_.begin(), exr_bytes_.end()};
  }

 private:
  enum class Sync { kNone, kFsyncEach, kSyncfsPerBatch };
  using Body = std::function<void(bool keep)>;  // keep: store the output for the next stage
  using Setup = std::function<void()>;          // untimed, before each timed repetition

  // A stage the import runs: timed `reps` times, then run once more to keep its output.
  void Measure(const std::string& name, const Setup& setup, const Body& body,
               bool in_import = true) {
    Measurement m{"stage", name, 1, false, corpus_.bytes, corpus_.frames, {}};
    m.Set(Time(
        options_.reps, [&] { body(false); }, setup));
    m.in_import = in_import;
    results_.push_back(m);
    body(true);
  }
  // A stage shown for comparison, not part of the import's sum.
  void Compare(const std::string& name, const Setup& setup, const Body& body) {
    Measure(name, setup, body, false);
  }
  std::function<void(bool)> Call(void (StageRunner::*step)(bool)) {
    return [this, step](bool keep) { (this->*step)(keep); };
  }

  void RunCpuStages();
  void RunEncodeStages();
  void RunWriteStages();
  void ReadAll(bool keep);
  void HashSources(bool keep);
  void ParseAll(bool keep);
  void CopyRaws() { data_.raws_to_build = data_.raws; }
  void BuildAll(bool keep);
  void DescribeAll(bool keep);
  void HashData(bool keep);
  void EncodeAll(TakeLayout layout, int level, bool keep);
  void WriteAll(Sync sync);

  const Corpus& corpus_;
  const Options& options_;
  StageData data_;
  std::vector<Measurement> results_;
  std::map<std::string, uint64_t> exr_bytes_;  // by EncodingName
  fs::path write_root_;
  int write_round_ = 0;
  uint64_t sink_ = 0;  // every dropped output leaves a trace here, so nothing is optimised away
};

void StageRunner::RunCpuStages() {
  Measure("read file", {}, Call(&StageRunner::ReadAll));
  Measure("sha256 source", {}, Call(&StageRunner::HashSources));
  Measure("parse", {}, Call(&StageRunner::ParseAll));
  // The importer hands the parsed values over (BuildTakes(RawBvh&&)), so each timed repetition
  // builds from its own copy of the parse output.
  const Setup copy_raws = [this] { CopyRaws(); };
  Measure("build takes", copy_raws, Call(&StageRunner::BuildAll));
  Measure("skeleton json + hash", {}, Call(&StageRunner::DescribeAll));
  Measure("sha256 data", {}, Call(&StageRunner::HashData));
}

std::string EncodingName(TakeLayout layout, int level) {
  return std::string(layout == TakeLayout::kChannelChunks ? "layout 2 (chunks)"
                                                          : "layout 1 (zip)") +
         " level " + std::to_string(level);
}

// The default encoding feeds the write stages; other levels, and layout 1 (one scanline per
// frame, what databases before layout 2 hold) at its former default level 1, are shown for
// comparison; level 0 shows what an encoder costs without deflate.
void StageRunner::RunEncodeStages() {
  const int level = ImportOptions{}.zip_level;
  Measure("exr encode " + EncodingName(kCurrentTakeLayout, level) + " (default)", {},
          [this, level](bool keep) { EncodeAll(kCurrentTakeLayout, level, keep); });
  const std::pair<TakeLayout, int> others[] = {
      {TakeLayout::kChannelChunks, 0}, {TakeLayout::kChannelChunks, 1},
      {TakeLayout::kChannelChunks, 2}, {TakeLayout::kChannelChunks, 3},
      {TakeLayout::kChannelChunks, 4}, {TakeLayout::kChannelChunks, 5},
      {TakeLayout::kChannelChunks, 6}, {TakeLayout::kChannelChunks, 12},
      {TakeLayout::kFrameScanlines, 1}};
  for (const auto& other : others) {
    // Named copies, not structured bindings: clang 14 cannot capture those in a lambda.
    const TakeLayout other_layout = other.first;
    const int other_level = other.second;
    if (other_layout == kCurrentTakeLayout && other_level == level) continue;
    const std::string name = "exr encode " + EncodingName(other_layout, other_level);
    Compare(name, {}, [this, other_layout, other_level](bool) {
      EncodeAll(other_layout, other_level, false);
    });
    if (exr_bytes_[EncodingName(other_layout, other_level)] == 0) results_.pop_back();
  }
}

// Writing the default-level EXRs, three ways: page cache only; what ImportFiles does (a syncfs
// and a directory fsync per batch of 64); and one fsync per file (the earlier scheme). Every
// repetition starts with nothing dirty in the page cache (a sync first, untimed).
void StageRunner::RunWriteStages() {
  write_root_ = fs::path(options_.temp) / ("mogra-bench-write-" + std::to_string(::getpid()));
  const auto flush = [] { ::sync(); };
  Compare("write exr, no sync", flush, [this](bool) { WriteAll(Sync::kNone); });
  Measure("write exr + syncfs per 64 files (import)", flush,
          [this](bool) { WriteAll(Sync::kSyncfsPerBatch); });
  Compare("write exr + fsync per file", flush, [this](bool) { WriteAll(Sync::kFsyncEach); });
  std::error_code ignored;
  fs::remove_all(write_root_, ignored);
}

void StageRunner::ReadAll(bool) {
  uint64_t bytes = 0;
  for (const SourceFile& file : corpus_.files) {
    auto text = ReadWholeFile(file.path);
    if (text) bytes += text->size();
  }
  if (bytes != corpus_.bytes) std::cerr << "warning: read " << bytes << " bytes\n";
}

void StageRunner::HashSources(bool keep) {
  for (const SourceFile& file : corpus_.files) {
    std::string sha = Sha256Hex(file.text);
    sink_ += sha[0];
    if (keep) data_.source_sha.push_back(std::move(sha));
  }
}

void StageRunner::ParseAll(bool keep) {
  for (const SourceFile& file : corpus_.files) {
    auto raw = ParseBvh(file.text, file.path);
    if (!raw) continue;
    sink_ += raw->frame_count;
    if (keep) data_.raws.push_back(std::move(*raw));
  }
}

void StageRunner::BuildAll(bool keep) {
  std::vector<RawBvh>& raws = keep ? data_.raws : data_.raws_to_build;
  for (size_t i = 0; i < raws.size(); ++i) {
    auto takes = BuildTakes(std::move(raws[i]), fs::path(corpus_.files[i].path).stem().string());
    if (!takes) continue;
    sink_ += takes->size();
    if (!keep) continue;
    for (Take& take : *takes) {
      data_.takes.push_back(std::move(take));
      data_.take_file.push_back(i);
    }
  }
  raws.clear();
}

// What the importer derives from the skeleton: its JSON (catalog + EXR header) and its hash.
void StageRunner::DescribeAll(bool keep) {
  for (size_t t = 0; t < data_.takes.size(); ++t) {
    const Take& take = data_.takes[t];
    std::string json = SkeletonToJson(take.skeleton);
    sink_ += Sha256Hex(json)[0];
    if (!keep) continue;
    data_.headers.push_back({take.motion.frame_time(), take.units.metres_per_unit,
                             data_.source_sha[data_.take_file[t]], std::move(json)});
  }
}

void StageRunner::HashData(bool) {
  for (const Take& take : data_.takes) sink_ += Sha256Hex(take.motion.values())[0];
}

void StageRunner::EncodeAll(TakeLayout layout, int level, bool keep) {
  uint64_t bytes = 0;
  TakeEncoding encoding;
  encoding.layout = layout;
  encoding.level = level;
  for (size_t t = 0; t < data_.takes.size(); ++t) {
    const Take& take = data_.takes[t];
    auto exr = EncodeTakeExr(take.skeleton, take.motion, data_.headers[t], encoding);
    if (!exr) continue;
    bytes += exr->size();
    if (keep) data_.exrs.push_back(std::move(*exr));
  }
  exr_bytes_[EncodingName(layout, level)] = bytes;
}

bool WriteFile(const std::string& path, const std::string& bytes, bool sync) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t put = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (put <= 0) break;
    done += static_cast<size_t>(put);
  }
  const bool ok = done == bytes.size() && (!sync || ::fsync(fd) == 0);
  return ::close(fd) == 0 && ok;
}

// syncfs of the filesystem holding `dir`, then an fsync of `dir` itself.
bool SyncBatch(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::syncfs(fd) == 0 && ::fsync(fd) == 0;
  return ::close(fd) == 0 && ok;
}

// Each repetition writes into a fresh directory (new files, like the importer's temp files);
// the directories are removed after the stage, untimed.
void StageRunner::WriteAll(Sync sync) {
  constexpr size_t kBatch = 64;  // the importer's kMaxBatchFiles
  const fs::path dir = write_root_ / std::to_string(write_round_++);
  fs::create_directories(dir);
  bool ok = true;
  for (size_t t = 0; t < data_.exrs.size() && ok; ++t) {
    ok = WriteFile((dir / (std::to_string(t) + ".exr")).string(), data_.exrs[t],
                   sync == Sync::kFsyncEach);
    const bool batch_end = (t + 1) % kBatch == 0 || t + 1 == data_.exrs.size();
    if (ok && sync == Sync::kSyncfsPerBatch && batch_end) ok = SyncBatch(dir);
  }
  if (!ok) std::cerr << "warning: cannot write under " << dir << "\n";
}

// ---------------------------------------------------------------------------------------------
// End-to-end import through the library

struct DatabaseSize {
  unsigned jobs = 0;
  uint64_t catalog_bytes = 0;  // catalog.sqlite (+ -wal/-shm if left)
  uint64_t takes_bytes = 0;    // takes/*.exr
  size_t take_files = 0;
};

uint64_t DirectoryBytes(const fs::path& dir, size_t* count) {
  uint64_t total = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    total += entry.file_size();
    if (count) ++*count;
  }
  return total;
}

DatabaseSize MeasureDatabase(const fs::path& library, unsigned jobs) {
  DatabaseSize size{jobs, 0, 0, 0};
  for (const char* suffix : {"", "-wal", "-shm"}) {
    std::error_code ec;
    const auto bytes = fs::file_size(library / ("catalog.sqlite" + std::string(suffix)), ec);
    if (!ec) size.catalog_bytes += bytes;
  }
  size.takes_bytes = DirectoryBytes(library / "takes", &size.take_files);
  return size;
}

struct ImportRun {
  double seconds = 0.0, cpu_seconds = 0.0;
  uint64_t frames = 0;
  size_t imported = 0, failed = 0;
  DatabaseSize size;
};

// One import into a fresh library; only ImportFiles is timed. The library is closed (so SQLite
// checkpoints its WAL) before the database is measured.
Result<ImportRun> ImportOnce(const Corpus& corpus, const fs::path& dir, unsigned jobs) {
  ImportRun run;
  const fs::path library_path = dir / "lib.mogra";
  {
    auto library = Library::Create(library_path.string());
    if (!library) return library.error();
    ImportOptions options;
    for (const SourceFile& file : corpus.files) options.inputs.push_back(file.path);
    options.jobs = jobs;
    ::sync();  // start with nothing dirty: the import's syncfs should flush only its own files
    const Stopwatch watch;
    auto report = ImportFiles(*library, options);
    run.seconds = watch.WallSeconds();
    run.cpu_seconds = watch.CpuSeconds();
    if (!report) return report.error();
    run.frames = report->frames;
    run.imported = report->imported;
    run.failed = report->failed;
  }
  run.size = MeasureDatabase(library_path, jobs);
  return run;
}

Result<Measurement> MeasureImport(const Corpus& corpus, const Options& options, unsigned jobs,
                                  DatabaseSize& size) {
  Measurement m;
  m.section = "import";
  m.name = "import end-to-end (jobs=" + std::to_string(jobs) + ")";
  m.threads = jobs;
  m.bytes = corpus.bytes;
  std::vector<double> seconds, cpu;
  for (int r = 0; r < options.reps; ++r) {
    const fs::path dir = fs::path(options.temp) /
                         ("mogra-bench-" + std::to_string(::getpid()) + "-" + std::to_string(r));
    fs::create_directories(dir);
    auto run = ImportOnce(corpus, dir, jobs);
    std::error_code ignored;
    fs::remove_all(dir, ignored);
    if (!run) return run.error();
    if (run->imported != corpus.files.size() || run->failed) {
      return MakeError(ErrorCode::kInternal, "import imported " + std::to_string(run->imported) +
                                                 " of " + std::to_string(corpus.files.size()));
    }
    seconds.push_back(run->seconds);
    cpu.push_back(run->cpu_seconds);
    m.frames = run->frames;
    size = run->size;
  }
  m.Set({Summarize(seconds), Summarize(cpu).median});
  return m;
}

// ---------------------------------------------------------------------------------------------
// Report

struct Report {
  Machine machine;
  Options options;
  std::string corpus_root;
  size_t files = 0;
  uint64_t bytes = 0, frames = 0;
  std::vector<std::string> rejected;
  std::vector<Measurement> results;
  std::vector<DatabaseSize> databases;
  std::vector<std::pair<std::string, uint64_t>> exr_sizes;
  uint64_t float_bytes = 0;
};

const Measurement* Find(const Report& report, std::string_view section, std::string_view prefix) {
  for (const Measurement& m : report.results) {
    if (m.section == section && m.name.rfind(prefix, 0) == 0) return &m;
  }
  return nullptr;
}

double Mb(uint64_t bytes) {
  return bytes / kMega;
}

void PrintHeader(const Report& r) {
  const Machine& m = r.machine;
  std::printf("mogra import benchmark   %s\n", m.date.c_str());
  std::printf("machine  %s, %u cores (hardware_concurrency)\n", m.cpu_model.c_str(), m.cores);
  std::printf("load     %s before, %s after (1/5/15 min; above 0 = other work running)\n",
              m.load_before.c_str(), m.load_after.c_str());
  std::printf("build    %s%s, %s\n", m.build_type.c_str(), m.asserts ? " (asserts ON)" : "",
              m.compiler.c_str());
  std::printf("corpus   %s: %zu files, %.1f MB BVH, %llu frames", r.corpus_root.c_str(), r.files,
              Mb(r.bytes), static_cast<unsigned long long>(r.frames));
  std::printf("%s\n", r.rejected.empty() ? "" : " (some files rejected, see stderr)");
  std::printf("reps     %d per configuration: median [min - max]; MB = 10^6 bytes of BVH text\n",
              r.options.reps);
}

void PrintThroughput(const Report& r) {
  std::printf("\n%-40s %7s %9s %21s %12s %10s %9s\n", "Throughput", "threads", "MB/s",
              "[min - max]", "frames/s", "MB/s/core", "MB/cpu-s");
  for (const Measurement& m : r.results) {
    if (m.section == "stage") continue;
    std::printf("%-40s %7u %9.1f   [%7.1f - %7.1f] %12.0f %10.1f %9.1f\n", m.name.c_str(),
                m.threads, m.Mbps(), m.MbpsLow(), m.MbpsHigh(), m.FramesPerSecond(),
                m.MbpsPerCore(), m.MbpsPerCpuSecond());
  }
}

void PrintStageRow(const Measurement& m, double pipeline) {
  std::printf("%-40s %10.1f %9.1f   [%7.1f - %7.1f] %6.1f%% %8.1f%s\n", m.name.c_str(),
              m.seconds.median * 1e3, m.Mbps(), m.MbpsLow(), m.MbpsHigh(),
              100.0 * m.seconds.median / pipeline, m.cpu_seconds * 1e3, m.in_import ? "" : " *");
}

// Shares are of the sum of the stages an import runs (rows marked * are not in that sum).
void PrintStages(const Report& r) {
  std::printf("\n%-40s %10s %9s %21s %7s %8s\n", "Stage breakdown (1 thread)", "ms", "MB/s",
              "[min - max]", "share", "cpu ms");
  double pipeline = 0.0, pipeline_cpu = 0.0;
  for (const Measurement& m : r.results) {
    if (m.section != "stage" || !m.in_import) continue;
    pipeline += m.seconds.median;
    pipeline_cpu += m.cpu_seconds;
  }
  for (const Measurement& m : r.results) {
    if (m.section == "stage") PrintStageRow(m, pipeline);
  }
  std::printf("%-40s %10.1f %9.1f %31s %8.1f\n", "sum of the import's stages", pipeline * 1e3,
              Mb(r.bytes) / pipeline, "", pipeline_cpu * 1e3);
  if (const Measurement* e2e = Find(r, "import", "import end-to-end (jobs=1)")) {
    std::printf("%-40s %10.1f %9.1f %31s %8.1f   (stages: %.0f%% of its CPU)\n",
                "import end-to-end (jobs=1), measured", e2e->seconds.median * 1e3, e2e->Mbps(), "",
                e2e->cpu_seconds * 1e3, 100.0 * pipeline_cpu / e2e->cpu_seconds);
  }
}

void PrintSizes(const Report& r) {
  std::printf("\n%-40s %10s %10s %10s %8s\n", "Database size", "catalog", "takes/", "total",
              "vs BVH");
  for (const DatabaseSize& d : r.databases) {
    const uint64_t total = d.catalog_bytes + d.takes_bytes;
    const std::string name = "library after import (jobs=" + std::to_string(d.jobs) + ")";
    std::printf("%-40s %7.2f MB %7.2f MB %7.2f MB %7.3fx\n", name.c_str(), Mb(d.catalog_bytes),
                Mb(d.takes_bytes), Mb(total), static_cast<double>(total) / r.bytes);
  }
  for (const auto& [encoding, bytes] : r.exr_sizes) {
    const std::string name = "EXR files, " + encoding;
    std::printf("%-40s %10s %7.2f MB %10s %7.3fx\n", name.c_str(), "", Mb(bytes), "",
                static_cast<double>(bytes) / r.bytes);
  }
  std::printf("%-40s %10s %7.2f MB %10s %7.3fx\n", "motion as raw floats (no header)", "",
              Mb(r.float_bytes), "", static_cast<double>(r.float_bytes) / r.bytes);
  std::printf("%-40s %10s %10s %7.2f MB\n", "BVH text", "", "", Mb(r.bytes));
}

nlohmann::json SpreadJson(double median, double min, double max) {
  return {{"median", median}, {"min", min}, {"max", max}};
}

nlohmann::json MeasurementJson(const Measurement& m) {
  return {{"section", m.section},
          {"name", m.name},
          {"threads", m.threads},
          {"synthetic", m.synthetic},
          {"bytes", m.bytes},
          {"frames", m.frames},
          {"seconds", SpreadJson(m.seconds.median, m.seconds.min, m.seconds.max)},
          {"mb_per_s", SpreadJson(m.Mbps(), m.MbpsLow(), m.MbpsHigh())},
          {"frames_per_s", m.FramesPerSecond()},
          {"mb_per_s_per_core", m.MbpsPerCore()},
          {"cpu_seconds", m.cpu_seconds},
          {"mb_per_cpu_s", m.MbpsPerCpuSecond()},
          {"in_import", m.in_import}};
}

nlohmann::json MachineJson(const Machine& m) {
  return {{"cpu_model", m.cpu_model},     {"cores", m.cores},
          {"build_type", m.build_type},   {"asserts", m.asserts},
          {"compiler", m.compiler},       {"loadavg_before", m.load_before},
          {"loadavg_after", m.load_after}};
}

nlohmann::json DatabaseJson(const DatabaseSize& d, uint64_t bvh_bytes) {
  return {{"jobs", d.jobs},
          {"catalog_bytes", d.catalog_bytes},
          {"takes_bytes", d.takes_bytes},
          {"take_files", d.take_files},
          {"bvh_bytes", bvh_bytes},
          {"ratio", static_cast<double>(d.catalog_bytes + d.takes_bytes) / bvh_bytes}};
}

nlohmann::json ReportJson(const Report& r) {
  nlohmann::json json = {{"date", r.machine.date},
                         {"machine", MachineJson(r.machine)},
                         {"corpus",
                          {{"root", r.corpus_root},
                           {"files", r.files},
                           {"bytes", r.bytes},
                           {"frames", r.frames},
                           {"rejected", r.rejected}}},
                         {"reps", r.options.reps},
                         {"scale_copies", r.options.scale_copies},
                         {"motion_float_bytes", r.float_bytes}};
  for (const Measurement& m : r.results) json["results"].push_back(MeasurementJson(m));
  for (const DatabaseSize& d : r.databases) json["database"].push_back(DatabaseJson(d, r.bytes));
  for (const auto& [encoding, bytes] : r.exr_sizes) {
    json["exr_files"].push_back({{"encoding", encoding}, {"bytes", bytes}});
  }
  return json;
}

// ---------------------------------------------------------------------------------------------
// Main

void Progress(const Options& options, const std::string& what) {
  std::cerr << "[bench] " << what << (options.json ? "\n" : "...\n") << std::flush;
}

// 1, and the parallel thread count when there is more than one core to use.
std::vector<unsigned> ThreadCounts(unsigned threads) {
  return threads > 1 ? std::vector<unsigned>{1, threads} : std::vector<unsigned>{1};
}

void RunThroughput(const Corpus& corpus, const Options& options, unsigned threads, Report& report) {
  const Workload real = MakeWorkload(corpus, 1);
  for (unsigned n : ThreadCounts(threads)) {
    report.results.push_back(MeasureShares("parse only", real, n, options.reps, ParseShare));
  }
  if (options.scale_copies > 1) {
    const Workload synthetic = MakeWorkload(corpus, options.scale_copies);
    const std::string name = "parse only (synthetic x" + std::to_string(options.scale_copies) + ")";
    for (unsigned n : ThreadCounts(threads)) {
      report.results.push_back(MeasureShares(name, synthetic, n, options.reps, ParseShare));
    }
  }
  for (unsigned n : ThreadCounts(threads)) {
    report.results.push_back(
        MeasureShares("parse + BuildTakes", real, n, options.reps, ParseBuildShare));
  }
}

Status RunImports(const Corpus& corpus, const Options& options, unsigned threads, Report& report) {
  for (unsigned jobs : ThreadCounts(threads)) {
    Progress(options, "import end-to-end, jobs=" + std::to_string(jobs));
    DatabaseSize size;
    auto m = MeasureImport(corpus, options, jobs, size);
    if (!m) return m.error();
    report.results.push_back(*m);
    report.databases.push_back(size);
  }
  return Status::Ok();
}

// Nothing measured (no bytes, no frames, or a zero time) is an error, not a result.
bool MeasuredSomething(const Report& report) {
  if (report.results.empty()) return false;
  for (const Measurement& m : report.results) {
    if (m.bytes == 0 || m.frames == 0 || m.seconds.median <= 0.0) return false;
  }
  return true;
}

Status MeasureAll(const Corpus& corpus, const Options& options, Report& report) {
  const unsigned threads =
      std::min<unsigned>(options.jobs ? options.jobs : Cores(), corpus.files.size());
  Progress(options, "parse throughput");
  RunThroughput(corpus, options, threads, report);
  Progress(options, "stage breakdown");
  StageRunner stages(corpus, options);
  for (Measurement& m : stages.Run()) report.results.push_back(std::move(m));
  report.exr_sizes = stages.ExrSizes();
  report.float_bytes = stages.FloatBytes();
  return RunImports(corpus, options, threads, report);
}

void PrintReport(const Report& report) {
  if (report.options.json) {
    std::cout << ReportJson(report).dump(2) << "\n";
    return;
  }
  PrintHeader(report);
  PrintThroughput(report);
  PrintStages(report);
  PrintSizes(report);
}

int Run(const Options& options) {
  Report report;
  report.machine = DescribeMachine();
  report.options = options;
  report.corpus_root = options.samples;
  Progress(options, "reading " + options.samples);
  const Corpus corpus = LoadCorpus(options.samples);
  for (const std::string& message : corpus.rejected) std::cerr << "rejected: " << message << "\n";
  if (corpus.files.empty()) {
    std::cerr << "no readable BVH files under '" << options.samples
              << "' (set MOGRA_SAMPLES or --samples)\n";
    return kExitSkip;
  }
  report.files = corpus.files.size();
  report.bytes = corpus.bytes;
  report.frames = corpus.frames;
  report.rejected = corpus.rejected;
  if (Status measured = MeasureAll(corpus, options, report); !measured) {
    std::cerr << "import failed: " << measured.error().message << "\n";
    return 1;
  }
  report.machine.load_after = LoadAverage();
  if (!MeasuredSomething(report)) {
    std::cerr << "error: a configuration measured nothing\n";
    return 1;
  }
  PrintReport(report);
  return 0;
}

}  // namespace
}  // namespace mogra::bench

int main(int argc, char** argv) {
  return mogra::bench::GuardedMain(
      "mogra_bench_import", argc, argv, [](int arg_count, char** args) {
        mogra::bench::Options options;
        if (const int parsed = mogra::bench::ParseOptions(arg_count, args, options); parsed != 0) {
          return parsed < 0 ? 0 : parsed;
        }
        return mogra::bench::Run(options);
      });
}
