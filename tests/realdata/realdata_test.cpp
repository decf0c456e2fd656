// The whole sample corpus through the database: import, counts against the files, BVH round
// trip through the EXR store, FK against an independent reference, and physical sanity (walks
// move forward, feet reach the ground).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "core/file_io.h"
#include "core/fk.h"
#include "db/import.h"
#include "db/library.h"
#include "importers/bvh_reader.h"
#include "importers/bvh_writer.h"
#include "tests/support/reference_fk.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;

// What a file says about itself, counted with text tools only (no BVH parser).
struct FileFacts {
  size_t joints = 0;         // ROOT + JOINT lines
  size_t frames_header = 0;  // "Frames: N"
  size_t frame_lines = 0;    // non-empty lines after "Frame Time:"
};

// "ROOT name" or "JOINT name" after any indentation.
bool IsJointLine(const std::string& line) {
  const size_t start = line.find_first_not_of(" \t");
  if (start == std::string::npos) return false;
  for (const std::string keyword : {"ROOT", "JOINT"}) {
    if (line.compare(start, keyword.size(), keyword) == 0 && start + keyword.size() < line.size() &&
        (line[start + keyword.size()] == ' ' || line[start + keyword.size()] == '\t')) {
      return true;
    }
  }
  return false;
}

FileFacts CountFileFacts(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  FileFacts facts;
  bool in_motion = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (in_motion) {
      if (line.find_first_not_of(" \t") != std::string::npos) ++facts.frame_lines;
    } else if (IsJointLine(line)) {
      ++facts.joints;
    } else if (line.rfind("Frames:", 0) == 0) {
      facts.frames_header = std::stoul(line.substr(7));
    } else if (line.rfind("Frame Time:", 0) == 0) {
      in_motion = true;
    }
  }
  return facts;
}

// The corpus imported once for the whole suite.
class RealData : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    files_ = test::SampleBvhFiles();
    if (files_.empty()) return;
    dir_ = new test::TempDir();
    auto library = Library::Create((dir_->path() / "corpus.mogra").string());
    ASSERT_TRUE(library.ok()) << library.error().message;
    library_ = new Library(std::move(*library));
    ImportOptions options;
    options.inputs = {test::SamplesDir().string()};
    options.jobs = 2;
    auto report = ImportFiles(*library_, options);
    ASSERT_TRUE(report.ok()) << report.error().message;
    report_ = new ImportReport(std::move(*report));
  }
  static void TearDownTestSuite() {
    delete report_;
    delete library_;
    delete dir_;
  }
  void SetUp() override {
    if (files_.empty()) GTEST_SKIP() << "no sample corpus at " << test::SamplesDir();
    ASSERT_NE(library_, nullptr);
  }

  // take id of each imported file (single-root files: one take each).
  static int64_t TakeOf(const fs::path& file) {
    for (const ImportedFile& entry : report_->files) {
      if (fs::path(entry.path) == file && !entry.take_ids.empty()) return entry.take_ids.front();
    }
    return 0;
  }

  static std::vector<fs::path> files_;
  static test::TempDir* dir_;
  static Library* library_;
  static ImportReport* report_;
};

std::vector<fs::path> RealData::files_;
test::TempDir* RealData::dir_ = nullptr;
Library* RealData::library_ = nullptr;
ImportReport* RealData::report_ = nullptr;

TEST_F(RealData, EveryFileImports) {
  EXPECT_EQ(report_->failed, 0u);
  EXPECT_EQ(report_->imported, files_.size());
  for (const ImportedFile& file : report_->files) {
    EXPECT_EQ(file.outcome, ImportOutcome::kImported) << file.path << ": " << file.message;
  }
}

TEST_F(RealData, JointAndFrameCountsMatchTheFiles) {
  for (const fs::path& file : files_) {
    const FileFacts facts = CountFileFacts(file);
    auto take = library_->GetTake(TakeOf(file));
    ASSERT_TRUE(take.ok()) << file;
    EXPECT_EQ(take->joint_count, facts.joints) << file;
    EXPECT_EQ(take->frames, facts.frames_header) << file;
    EXPECT_EQ(take->frames, facts.frame_lines) << file;
  }
}

TEST_F(RealData, BvhRoundTripThroughTheDatabaseIsWithin1e4) {
  for (const fs::path& file : files_) {
    auto original = ReadBvhFile(file.string());
    ASSERT_TRUE(original.ok()) << original.error().message;
    auto take = library_->LoadTake(TakeOf(file));
    ASSERT_TRUE(take.ok()) << take.error().message;
    const std::string text = WriteBvh(take->skeleton, take->motion, take->units.metres_per_unit);
    auto exported = ParseBvh(text, "exported");
    ASSERT_TRUE(exported.ok()) << exported.error().message;
    ASSERT_EQ(exported->channel_count, original->channel_count) << file;
    ASSERT_EQ(exported->frame_count, original->frame_count) << file;
    EXPECT_NEAR(exported->frame_time, original->frame_time, 1e-12) << file;
    const auto& a = original->skeletons[0].joints;
    const auto& b = exported->skeletons[0].joints;
    ASSERT_EQ(a.size(), b.size());
    for (size_t j = 0; j < a.size(); ++j) {
      EXPECT_EQ(a[j].name, b[j].name);
      EXPECT_EQ(a[j].parent, b[j].parent);
      EXPECT_EQ(a[j].channels, b[j].channels);
      for (int axis = 0; axis < 3; ++axis)
        EXPECT_NEAR(a[j].offset[axis], b[j].offset[axis], 1e-4) << a[j].name;
    }
    double worst = 0.0;
    for (size_t i = 0; i < original->values.size(); ++i) {
      worst = std::max(worst, std::abs(double(original->values[i]) - double(exported->values[i])));
    }
    EXPECT_LE(worst, 1e-4) << file;
  }
}

TEST_F(RealData, ForwardKinematicsMatchesTheIndependentReference) {
  for (const fs::path& file : files_) {
    auto raw = ReadBvhFile(file.string());
    ASSERT_TRUE(raw.ok());
    auto take = library_->LoadTake(TakeOf(file));
    ASSERT_TRUE(take.ok());
    const uint32_t n = take->skeleton.joint_count();
    std::vector<glm::vec3> positions(n);
    std::vector<glm::quat> rotations(n);
    double worst = 0.0;
    for (uint32_t f = 0; f < take->motion.frame_count(); f += 7) {
      ComputeGlobalPose(take->skeleton, take->motion.frame(f), positions, rotations);
      const auto expected = test::ReferencePositions(*raw, 0, f, take->units.metres_per_unit);
      for (uint32_t j = 0; j < n; ++j) {
        for (int axis = 0; axis < 3; ++axis)
          worst = std::max(worst, std::abs(expected[j][axis] - positions[j][axis]));
      }
    }
    EXPECT_LT(worst, 1e-4) << file << " (metres)";
  }
}

// Left and right hip joints under the naming schemes of the corpus.
std::pair<int32_t, int32_t> FindHips(const Skeleton& skeleton) {
  for (const auto& [left, right] : std::vector<std::pair<const char*, const char*>>{
           {"LeftUpLeg", "RightUpLeg"}, {"UpperLeg_L", "UpperLeg_R"}, {"LeftHip", "RightHip"}}) {
    const int32_t l = skeleton.FindJoint(left), r = skeleton.FindJoint(right);
    if (l >= 0 && r >= 0) return {l, r};
  }
  return {-1, -1};
}

// Mean cosine between the travel direction and the body's facing (perpendicular to the hip line,
// on the ground), over windows in which the pelvis moved at least 0.3 m/s. `speed` gets the
// pelvis' mean ground speed between the first and last frame.
double ForwardAlignment(const Take& take, double* speed) {
  const auto [left, right] = FindHips(take.skeleton);
  EXPECT_GE(left, 0);
  const int32_t pelvis = take.skeleton.parent(left);  // the BVH root may be a static joint (Bandai)
  const uint32_t n = take.skeleton.joint_count(), frames = take.motion.frame_count();
  std::vector<glm::vec3> positions(static_cast<size_t>(frames) * n);
  ComputeGlobalPoses(take.skeleton, take.motion, 0, frames, positions, {});
  // One-second windows, or half the take for the short loopable cycles (Bandai "normal" takes).
  const uint32_t window = std::max<uint32_t>(
      2, std::min<uint32_t>(static_cast<uint32_t>(std::lround(1.0 / take.motion.frame_time())),
                            (frames - 2) / 2));
  const float min_travel = 0.3f * static_cast<float>(window * take.motion.frame_time());
  double sum = 0.0;
  int count = 0;
  glm::vec3 net = positions[static_cast<size_t>(frames - 1) * n + pelvis] -
                  positions[static_cast<size_t>(1) * n + pelvis];
  net.y = 0;
  *speed = glm::length(net) / ((frames - 2) * take.motion.frame_time());
  for (uint32_t f = 1; f + window < frames; f += window / 2) {
    const glm::vec3 from = positions[static_cast<size_t>(f) * n + pelvis];
    const glm::vec3 to = positions[static_cast<size_t>(f + window) * n + pelvis];
    glm::vec3 travel = to - from;
    travel.y = 0;
    if (glm::length(travel) < min_travel) continue;
    const size_t mid = static_cast<size_t>(f + window / 2) * n;
    glm::vec3 hip_line = positions[mid + left] - positions[mid + right];
    glm::vec3 facing = glm::cross(hip_line, glm::vec3(0, 1, 0));
    facing.y = 0;
    sum += glm::dot(glm::normalize(travel), glm::normalize(facing));
    ++count;
  }
  return count ? sum / count : 0.0;
}

TEST_F(RealData, WalksMoveForwardAndBackwalksBackward) {
  int checked = 0;
  for (const fs::path& file : files_) {
    const std::string name = file.stem().string();
    const bool forward =
        name.find("_walk_") != std::string::npos || name.find("_run_") != std::string::npos ||
        name.find("_dash_") != std::string::npos || name == "06_03" || name == "131_01";
    const bool backward = name.find("_walk-back_") != std::string::npos;
    if (!forward && !backward) continue;
    auto take = library_->LoadTake(TakeOf(file));
    ASSERT_TRUE(take.ok());
    double speed = 0.0;
    const double alignment = ForwardAlignment(*take, &speed);
    EXPECT_GT(speed, 0.25) << name << " should travel (m/s; a sad walk does 0.37)";
    if (forward) {
      EXPECT_GT(alignment, 0.8) << name << " moves " << alignment << " along its facing";
    } else {
      EXPECT_LT(alignment, -0.8) << name << " moves " << alignment << " along its facing";
    }
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

// Lowest point of the feet per frame (foot, ankle and toe joints and their end sites), in metres.
std::vector<float> LowestFootPoint(const Take& take) {
  const Skeleton& skeleton = take.skeleton;
  std::vector<bool> is_foot(skeleton.joint_count());
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    std::string name = skeleton.name(j);
    std::transform(name.begin(), name.end(), name.begin(), ::tolower);
    is_foot[j] = name.find("foot") != std::string::npos || name.find("toe") != std::string::npos ||
                 name.find("ankle") != std::string::npos;
  }
  const uint32_t n = skeleton.joint_count();
  std::vector<glm::vec3> positions(n), sites(skeleton.end_sites().size());
  std::vector<glm::quat> rotations(n);
  std::vector<float> lowest;
  for (uint32_t f = 0; f < take.motion.frame_count(); ++f) {
    ComputeGlobalPose(skeleton, take.motion.frame(f), positions, rotations);
    ComputeEndSitePositions(skeleton, positions, rotations, sites);
    float y = INFINITY;
    for (uint32_t j = 0; j < n; ++j) {
      if (is_foot[j]) y = std::min(y, positions[j].y);
    }
    for (size_t e = 0; e < sites.size(); ++e) {
      if (is_foot[skeleton.end_sites()[e].parent]) y = std::min(y, sites[e].y);
    }
    lowest.push_back(y);
  }
  return lowest;
}

// True when the foot chain ends in an End Site of zero length (Bandai Namco): then the lowest
// point is the toe joint's centre and the sole under it is not in the data.
bool ToeTipsAreModelled(const Skeleton& skeleton) {
  for (const EndSite& site : skeleton.end_sites()) {
    std::string name = skeleton.name(site.parent);
    std::transform(name.begin(), name.end(), name.begin(), ::tolower);
    if (name.find("toe") != std::string::npos && glm::length(site.offset) < 0.005f) return false;
  }
  return true;
}

// "Touches": the lowest foot point comes within 3 cm of y = 0 at some frame. "Does not sink":
// 95% of frames have it above -3 cm (capture glitches may dip once). For skeletons without toe
// tips, the toe joint centre rests about 4 cm above the floor, so 2 cm more are allowed.
TEST_F(RealData, FeetTouchTheGroundWithin3cm) {
  int checked = 0;
  for (const fs::path& file : files_) {
    // 102_09 is CMU's calibration trial: a static stance, feet 3.2 cm up throughout.
    if (file.stem() == "102_09") continue;
    auto take = library_->LoadTake(TakeOf(file));
    ASSERT_TRUE(take.ok());
    std::vector<float> lowest = LowestFootPoint(*take);
    // CMU conversions start with a synthetic T-pose frame; it is not capture.
    if (take->units.unit == "cmu") lowest.erase(lowest.begin());
    std::sort(lowest.begin(), lowest.end());
    const float allowance = ToeTipsAreModelled(take->skeleton) ? 0.0f : 0.02f;
    EXPECT_LE(lowest.front(), 0.03f + allowance)
        << file.stem() << ": lowest foot point over the take (m)";
    EXPECT_GE(lowest[lowest.size() / 20], -0.03f)
        << file.stem() << ": 5th percentile of the lowest foot point (m)";
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(files_.size()) - 1);
}

}  // namespace
}  // namespace mogra
