#include "synth/index_store.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <ctime>
#include <exception>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/json_nesting.h"
#include "db/clips.h"
#include "db/sha256.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
constexpr char kMagic[8] = {'M', 'O', 'G', 'R', 'A', 'B', 'N', 'D'};
constexpr uint32_t kDim = kBoundaryDimension;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

Error Corrupt(const std::string& directory, const std::string& what) {
  return MakeError(ErrorCode::kCorrupt, "transition index in '" + directory + "' is unusable: " +
                                            what + " (run 'mogra index --rebuild')");
}

// ---------------------------------------------------------------------------------------------
// The boundaries file: little-endian host layout (x86-64, aarch64), checked by the manifest's hash.

class Writer {
 public:
  template <class T>
  void Put(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void PutString(const std::string& s) {
    Put(static_cast<uint32_t>(s.size()));
    out += s;
  }
  void PutFloats(const std::vector<float>& v) {
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
  }
  std::string out;
};

class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  template <class T>
  bool Get(T& v) {
    if (in_.size() - at_ < sizeof(T)) return false;
    std::memcpy(&v, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool GetString(std::string& s) {
    uint32_t n = 0;
    if (!Get(n) || in_.size() - at_ < n) return false;
    s.assign(in_.data() + at_, n);
    at_ += n;
    return true;
  }
  bool GetFloats(std::vector<float>& v, size_t count) {
    if ((in_.size() - at_) / sizeof(float) < count) return false;
    v.resize(count);
    std::memcpy(v.data(), in_.data() + at_, count * sizeof(float));
    at_ += count * sizeof(float);
    return true;
  }
  bool done() const { return at_ == in_.size(); }

 private:
  std::string_view in_;
  size_t at_ = 0;
};

std::string EncodeBoundaries(const BoundarySet& set) {
  Writer w;
  w.out.append(kMagic, sizeof kMagic);
  w.Put(uint32_t{kIndexFormatVersion});
  w.Put(kDim);
  w.Put(uint64_t{set.clips.size()});
  w.Put(uint64_t{set.symbols.size()});
  w.Put(uint64_t{set.skipped.size()});
  w.Put(set.feature_options.window_seconds);
  w.Put(set.catalog_revision);
  for (const std::string& s : set.symbols) w.PutString(s);
  for (const BoundaryClip& c : set.clips) {
    w.Put(c.clip_id);
    w.Put(c.take_id);
    w.Put(c.first);
    w.Put(c.end);
    w.Put(c.symbol);
    w.Put(uint32_t{c.confirmed ? 1u : 0u});
  }
  for (const auto& [clip_id, reason] : set.skipped) {
    w.Put(clip_id);
    w.PutString(reason);
  }
  w.PutFloats(set.starts);
  w.PutFloats(set.ends);
  return std::move(w.out);
}

bool DecodeBoundaries(std::string_view bytes, BoundarySet& set) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return false;
  }
  Reader r(bytes.substr(sizeof kMagic));
  uint32_t version = 0, dim = 0;
  uint64_t clips = 0, symbols = 0, skipped = 0;
  if (!r.Get(version) || version != kIndexFormatVersion || !r.Get(dim) || dim != kDim) return false;
  if (!r.Get(clips) || !r.Get(symbols) || !r.Get(skipped)) return false;
  if (clips > bytes.size() || symbols > bytes.size() || skipped > bytes.size()) return false;
  if (!r.Get(set.feature_options.window_seconds) || !r.Get(set.catalog_revision)) return false;
  set.symbols.resize(symbols);
  for (std::string& s : set.symbols) {
    if (!r.GetString(s)) return false;
  }
  set.clips.resize(clips);
  for (BoundaryClip& c : set.clips) {
    uint32_t confirmed = 0;
    if (!r.Get(c.clip_id) || !r.Get(c.take_id) || !r.Get(c.first) || !r.Get(c.end) ||
        !r.Get(c.symbol) || !r.Get(confirmed) || c.symbol >= symbols) {
      return false;
    }
    c.confirmed = confirmed != 0;
  }
  set.skipped.resize(skipped);
  for (auto& [clip_id, reason] : set.skipped) {
    if (!r.Get(clip_id) || !r.GetString(reason)) return false;
  }
  return r.GetFloats(set.starts, clips * kDim) && r.GetFloats(set.ends, clips * kDim) && r.done();
}

// ---------------------------------------------------------------------------------------------
// Manifest

nlohmann::json FileEntry(const std::string& name, const std::string& bytes) {
  return {{"name", name}, {"bytes", bytes.size()}, {"sha256", Sha256Hex(bytes)}};
}

std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

struct Manifest {
  int64_t revision = 0;
  size_t clips = 0;
  TransitionIndexOptions options;
  std::vector<float> scales;
  std::string boundaries_name, boundaries_sha, flann_name, flann_sha;
  uint64_t boundaries_bytes = 0, flann_bytes = 0;
};

Result<Manifest> ReadManifest(const std::string& directory) {
  const std::string path = directory + "/manifest.json";
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    return MakeError(ErrorCode::kNotFound, "no transition index in '" + directory + "'");
  }
  auto text = ReadWholeFile(path);
  if (!text) return text.error();
  if (Status nesting = CheckJsonNesting(*text, path); !nesting) {
    return Corrupt(directory, nesting.error().message);
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(*text);
    if (j.at("format").get<int>() != kIndexFormatVersion) {
      return Corrupt(directory, "manifest format " + j.at("format").dump() + " is not " +
                                    std::to_string(kIndexFormatVersion));
    }
    Manifest m;
    m.revision = j.at("catalog_revision").get<int64_t>();
    m.clips = j.at("clips").get<size_t>();
    const auto& w = j.at("weights");
    m.options.weights = {w.at("pose").get<float>(), w.at("joint_velocity").get<float>(),
                         w.at("root_velocity").get<float>(), w.at("turning").get<float>()};
    const auto& f = j.at("flann");
    const std::string algorithm = f.at("algorithm").get<std::string>();
    if (algorithm == FlannAlgorithmName(FlannAlgorithm::kKMeansTree)) {
      m.options.algorithm = FlannAlgorithm::kKMeansTree;
    } else if (algorithm == FlannAlgorithmName(FlannAlgorithm::kKdForest)) {
      m.options.algorithm = FlannAlgorithm::kKdForest;
    } else if (algorithm == FlannAlgorithmName(FlannAlgorithm::kAutotuned)) {
      m.options.algorithm = FlannAlgorithm::kAutotuned;
    } else {
      return Corrupt(directory, "manifest names an unknown FLANN algorithm '" + algorithm + "'");
    }
    m.options.trees = f.at("trees").get<int>();
    m.options.branching = f.at("branching").get<int>();
    m.options.iterations = f.at("iterations").get<int>();
    m.options.checks = f.at("checks").get<int>();
    m.options.seed = f.at("seed").get<uint32_t>();
    m.options.exact = f.at("exact").get<bool>();
    const auto& search = j.at("search");
    m.options.exhaustive_threshold = search.at("exhaustive_threshold").get<uint32_t>();
    m.options.threshold_source = search.at("threshold_source").get<std::string>();
    m.scales = j.at("scales").get<std::vector<float>>();
    const auto& files = j.at("files");
    m.boundaries_name = files.at("boundaries").at("name").get<std::string>();
    m.boundaries_bytes = files.at("boundaries").at("bytes").get<uint64_t>();
    m.boundaries_sha = files.at("boundaries").at("sha256").get<std::string>();
    m.flann_name = files.at("flann").at("name").get<std::string>();
    m.flann_bytes = files.at("flann").at("bytes").get<uint64_t>();
    m.flann_sha = files.at("flann").at("sha256").get<std::string>();
    for (const std::string* name : {&m.boundaries_name, &m.flann_name}) {
      if (name->find('/') != std::string::npos || name->empty() || (*name)[0] == '.') {
        return Corrupt(directory, "manifest names a file outside the index directory");
      }
    }
    return m;
  } catch (const std::exception& e) {
    return Corrupt(directory, std::string("manifest.json: ") + e.what());
  }
}

// A data file's bytes, checked against the manifest.
Result<std::string> ReadChecked(const std::string& directory, const std::string& name,
                                uint64_t bytes, const std::string& sha) {
  const std::string path = directory + "/" + name;
  std::error_code ec;
  if (!fs::exists(path, ec)) return Corrupt(directory, name + " is missing");
  auto data = ReadWholeFile(path);
  if (!data) return Corrupt(directory, data.error().message);
  if (data->size() != bytes) {
    return Corrupt(directory, name + " holds " + std::to_string(data->size()) +
                                  " bytes, the manifest says " + std::to_string(bytes));
  }
  if (Sha256Hex(*data) != sha) return Corrupt(directory, name + " does not match its SHA-256");
  return data;
}

// An exclusive flock on <directory>/.lock for the lifetime of the object.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& directory)
      : fd_(::open((directory + "/.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ >= 0) ::flock(fd_, LOCK_EX);
  }
  ~DirectoryLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  bool ok() const { return fd_ >= 0; }

 private:
  int fd_;
};

}  // namespace

nlohmann::json TransitionSearchJson(const TransitionIndex& index) {
  nlohmann::json ranges = nlohmann::json::array();
  for (const SearchChoice& c : index.SearchPlan()) {
    ranges.push_back(
        {{"symbol", c.symbol < 0 ? std::string("*") : index.symbols()[size_t(c.symbol)]},
         {"rows", c.rows},
         {"search", c.flann ? "flann" : "exact"},
         {"checks", c.checks},
         {"reason", c.reason}});
  }
  return {{"exhaustive_threshold", index.options().exhaustive_threshold},
          {"threshold_source", index.options().threshold_source},
          {"ranges", ranges}};
}

std::string IndexDirectory(const Library& library) {
  return library.path() + "/index";
}

Status SaveTransitionIndex(const TransitionIndex& index, const std::string& directory) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) return MakeError(ErrorCode::kIo, "cannot create '" + directory + "': " + ec.message());
  DirectoryLock lock(directory);
  if (!lock.ok()) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot lock", directory));
  const BoundarySet& set = index.boundaries();
  auto flann = index.SerialiseFlann();
  if (!flann) return flann.error();
  const std::string boundaries = EncodeBoundaries(set);
  char tag[64];
  std::snprintf(tag, sizeof tag, "r%lld-%llx", static_cast<long long>(set.catalog_revision),
                static_cast<unsigned long long>(
                    std::chrono::system_clock::now().time_since_epoch().count() ^ ::getpid()));
  const std::string boundaries_name = std::string("boundaries-") + tag + ".bin";
  const std::string flann_name = std::string("flann-") + tag + ".bin";
  MOGRA_TRY(WriteFileAtomically(directory + "/" + boundaries_name, boundaries));
  MOGRA_TRY(WriteFileAtomically(directory + "/" + flann_name, *flann));
  const TransitionIndexOptions& o = index.options();
  const TransitionWeights& w = o.weights;
  nlohmann::json blocks = nlohmann::json::array();
  for (BoundaryBlock b : {BoundaryBlock::kPose, BoundaryBlock::kJointVelocity,
                          BoundaryBlock::kRootVelocity, BoundaryBlock::kTurning}) {
    const BoundaryBlockInfo info = BoundaryBlockOf(b);
    blocks.push_back({{"name", info.name}, {"offset", info.offset}, {"size", info.size}});
  }
  const std::span<const float> scales = index.normaliser().scales();
  const nlohmann::json manifest = {
      {"format", kIndexFormatVersion},
      {"catalog_revision", set.catalog_revision},
      {"built_at", NowUtc()},
      {"clips", set.clips.size()},
      {"skipped_clips", set.skipped.size()},
      {"symbols", set.symbols},
      {"features",
       {{"dimension", kDim},
        {"window_seconds", set.feature_options.window_seconds},
        {"blocks", blocks}}},
      {"weights",
       {{"pose", w.pose},
        {"joint_velocity", w.joint_velocity},
        {"root_velocity", w.root_velocity},
        {"turning", w.turning}}},
      {"flann",
       {{"algorithm", FlannAlgorithmName(o.algorithm)},
        {"trees", o.trees},
        {"branching", o.branching},
        {"iterations", o.iterations},
        {"checks", o.checks},
        {"seed", o.seed},
        {"exact", o.exact}}},
      {"search", TransitionSearchJson(index)},
      {"scales", std::vector<float>(scales.begin(), scales.end())},
      {"files",
       {{"boundaries", FileEntry(boundaries_name, boundaries)},
        {"flann", FileEntry(flann_name, *flann)}}},
  };
  MOGRA_TRY(WriteFileAtomically(directory + "/manifest.json", manifest.dump(2) + "\n"));
  // The old index's files, and temp files of writes that crashed (we hold the lock).
  for (const auto& entry : fs::directory_iterator(directory, ec)) {
    const std::string name = entry.path().filename().string();
    const bool ours = name.rfind("boundaries-", 0) == 0 || name.rfind("flann-", 0) == 0 ||
                      (name[0] == '.' && name.find(".tmp-") != std::string::npos);
    if (ours && name != boundaries_name && name != flann_name) fs::remove(entry.path(), ec);
  }
  return Status::Ok();
}

Result<TransitionIndex> LoadTransitionIndex(const std::string& directory) {
  auto manifest = ReadManifest(directory);
  if (!manifest) return manifest.error();
  auto boundaries = ReadChecked(directory, manifest->boundaries_name, manifest->boundaries_bytes,
                                manifest->boundaries_sha);
  if (!boundaries) return boundaries.error();
  auto flann =
      ReadChecked(directory, manifest->flann_name, manifest->flann_bytes, manifest->flann_sha);
  if (!flann) return flann.error();
  BoundarySet set;
  if (!DecodeBoundaries(*boundaries, set)) {
    return Corrupt(directory, manifest->boundaries_name + " is not a boundary file");
  }
  if (set.clips.size() != manifest->clips || set.catalog_revision != manifest->revision) {
    return Corrupt(directory, "the manifest and " + manifest->boundaries_name + " disagree");
  }
  auto normaliser = TransitionNormaliser::FromScales(manifest->scales, manifest->options.weights);
  if (!normaliser) return Corrupt(directory, normaliser.error().message);
  auto index = TransitionIndex::Restore(std::move(set), *normaliser, manifest->options, *flann);
  if (!index) return Corrupt(directory, index.error().message);
  return index;
}

const char* IndexStateName(IndexState state) {
  switch (state) {
    case IndexState::kFresh:
      return "fresh";
    case IndexState::kStale:
      return "stale";
    case IndexState::kMissing:
      return "missing";
    case IndexState::kCorrupt:
      return "corrupt";
  }
  return "?";
}

Result<IndexStatus> CheckTransitionIndex(Library& library) {
  IndexStatus status;
  auto revision = library.CatalogRevision();
  if (!revision) return revision.error();
  status.catalog_revision = *revision;
  auto expected = HasLabelledClips(library);
  if (!expected) return expected.error();
  status.expected = *expected;
  const std::string directory = IndexDirectory(library);
  auto manifest = ReadManifest(directory);
  if (!manifest) {
    if (manifest.error().code != ErrorCode::kNotFound) {
      status.state = IndexState::kCorrupt;
      status.message = manifest.error().message;
      return status;
    }
    status.state = IndexState::kMissing;
    status.message = status.expected ? "no transition index yet (run 'mogra index')"
                                     : "no transition index (no labelled clips to index)";
    return status;
  }
  status.built_revision = manifest->revision;
  status.clips = manifest->clips;
  for (const auto& [name, bytes, sha] :
       {std::tuple{manifest->boundaries_name, manifest->boundaries_bytes, manifest->boundaries_sha},
        std::tuple{manifest->flann_name, manifest->flann_bytes, manifest->flann_sha}}) {
    auto data = ReadChecked(directory, name, bytes, sha);
    if (!data) {
      status.state = IndexState::kCorrupt;
      status.message = data.error().message;
      return status;
    }
  }
  if (manifest->revision != *revision) {
    status.state = IndexState::kStale;
    status.message = "transition index is stale: built from catalog revision " +
                     std::to_string(manifest->revision) + ", the catalog is at revision " +
                     std::to_string(*revision) + " (run 'mogra index')";
  } else {
    status.state = IndexState::kFresh;
    status.message = "transition index is fresh: " + std::to_string(manifest->clips) +
                     " clip(s), catalog revision " + std::to_string(*revision);
  }
  return status;
}

Result<EnsureResult> EnsureTransitionIndex(Library& library, const EnsureOptions& options) {
  EnsureResult out;
  const std::string directory = IndexDirectory(library);
  auto revision = library.CatalogRevision();
  if (!revision) return revision.error();
  auto start = std::chrono::steady_clock::now();
  auto loaded = LoadTransitionIndex(directory);
  out.load_seconds = Seconds(start);
  if (loaded) {
    out.previous = loaded->boundaries().catalog_revision == *revision ? IndexState::kFresh
                                                                      : IndexState::kStale;
    if (out.previous == IndexState::kFresh && !options.rebuild) {
      out.index = std::move(*loaded);
      return out;
    }
  } else {
    out.previous =
        loaded.error().code == ErrorCode::kNotFound ? IndexState::kMissing : IndexState::kCorrupt;
  }
  start = std::chrono::steady_clock::now();
  // A stale index's features are reused for the takes whose clips kept their frames (not with
  // `rebuild`, which recomputes everything).
  const BoundarySet* previous = loaded && !options.rebuild ? &loaded->boundaries() : nullptr;
  auto set =
      CollectBoundaries(library, options.features, options.progress, previous, &out.reused_takes);
  if (!set) return set.error();
  out.collect_seconds = Seconds(start);
  start = std::chrono::steady_clock::now();
  auto built = TransitionIndex::Build(std::move(*set), options.index);
  if (!built) return built.error();
  out.build_seconds = Seconds(start);
  start = std::chrono::steady_clock::now();
  MOGRA_TRY(SaveTransitionIndex(*built, directory));
  out.save_seconds = Seconds(start);
  out.index = std::move(*built);
  out.built = true;
  return out;
}

Error WhyNotIndexed(Library& library, const TransitionIndex& index, int64_t clip_id) {
  auto clip = ClipStore(library, "").Get(clip_id);
  if (!clip) return clip.error();
  if (clip->symbol.empty()) {
    return MakeError(ErrorCode::kInvalidInput, "clip:" + std::to_string(clip_id) +
                                                   " has no symbol; label it first (mogra label "
                                                   "clip:" +
                                                   std::to_string(clip_id) + " SYMBOL)");
  }
  for (const auto& [id, reason] : index.boundaries().skipped) {
    if (id == clip_id) {
      return MakeError(ErrorCode::kUnsupported,
                       "clip:" + std::to_string(clip_id) + " has no boundary features: " + reason);
    }
  }
  return MakeError(ErrorCode::kNotFound,
                   "clip:" + std::to_string(clip_id) + " is not in the transition index");
}

}  // namespace mogra
