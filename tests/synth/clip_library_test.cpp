// LoadClipLibrary (issue 6) and the curated basketball library examples/basketball_library.csv.
// The real-corpus tests import the sample corpus once (with the mogra binary), apply the label
// track in C++ (clips confirmed, events from its `events` column) and load the library.
#include "synth/clip_library.h"

#include <gtest/gtest.h>

#include "core/euler.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <set>
#include <string>

#include "annotate/label_track.h"
#include "body/body_joints.h"
#include "body/dialects.h"
#include "core/fk.h"
#include "db/clips.h"
#include "grammars/mg_reader.h"
#include "importers/bvh_writer.h"
#include "tests/support/sample_takes.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

// Clips loaded from the catalog (not the trimmed variants AddTrimmedVariants adds).
size_t FullClips(const ClipLibrary& library) {
  return static_cast<size_t>(
      std::count_if(library.clips.begin(), library.clips.end(), [](const LibraryClip& c) {
        return c.trimmed_from < 0 && !c.mirrored && c.borrowed_from.empty();
      }));
}

const std::string kSource = MOGRA_SOURCE_DIR;

// ---- SetLocalRotation inverts LocalRotation for every rotation order (no corpus needed).
TEST(ClipLibrary, SetLocalRotationInvertsLocalRotationForEveryOrder) {
  const ChannelType x = ChannelType::kXrotation, y = ChannelType::kYrotation,
                    z = ChannelType::kZrotation;
  const std::vector<std::vector<ChannelType>> orders = {{x, y, z}, {x, z, y}, {y, x, z},
                                                        {y, z, x}, {z, x, y}, {z, y, x}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> angle(-170.0f, 170.0f);
  for (const auto& order : orders) {
    RawSkeleton raw;
    raw.joints.push_back({"root", -1, glm::dvec3(0.0), order, {glm::dvec3(0, 1, 0)}});
    auto skeleton = Skeleton::Build(raw);
    ASSERT_TRUE(skeleton.ok()) << skeleton.error().message;
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<float> in = {angle(rng), angle(rng) * 0.5f, angle(rng)};
      const glm::quat q = LocalRotation(*skeleton, 0, in);
      std::vector<float> out(3, 0.0f);
      SetLocalRotation(*skeleton, 0, glm::dquat(q), out);
      const glm::quat back = LocalRotation(*skeleton, 0, out);
      EXPECT_GT(std::abs(glm::dot(q, back)), 0.99999f)
          << "order " << ChannelTypeName(order[0]) << ChannelTypeName(order[1])
          << ChannelTypeName(order[2]);
    }
  }
}

// ---- The corpus, imported once, with the curated label track applied.
class CuratedLibrary : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (test::SampleBvhFiles().empty()) return;
    dir_ = new test::TempDir();
    db_ = (*dir_ / "basketball.mogra").string();
    const std::string mogra = test::MograBinary();
    if (std::system((mogra + " init " + db_ + " > /dev/null").c_str()) != 0 ||
        std::system(
            (mogra + " --db " + db_ + " import " + test::SamplesDir().string() + " > /dev/null")
                .c_str()) != 0) {
      return;
    }
    auto library = Library::Open(db_);
    if (!library.ok()) return;
    auto takes = library->ListTakes();
    if (!takes.ok()) return;
    for (const TakeRecord& t : *takes) infos_.push_back({t.id, t.name, t.frames, t.frame_time});
    const std::string text = test::ReadTextFile(kSource + "/examples/basketball_library.csv");
    auto rows = ParseLabelTrack(text, "basketball_library.csv", LabelFormat::kCsv, infos_);
    if (!rows.ok()) {
      parse_error_ = rows.error().message;
      return;
    }
    rows_ = *rows;
    ClipStore store(*library, "test");
    for (const LabelRow& row : rows_) {
      NewClip clip;
      clip.take_id = row.take_id;
      clip.first = row.first;
      clip.end = row.end;
      clip.symbol = row.symbol;
      clip.status = kConfirmed;
      if (!store.Add(clip).ok()) return;
      auto events = row.extras.find("events");
      if (events == row.extras.end()) continue;
      std::string list = events->second;
      size_t start = 0;
      while (start < list.size()) {
        size_t stop = list.find(';', start);
        if (stop == std::string::npos) stop = list.size();
        const std::string item = list.substr(start, stop - start);
        const size_t at = item.find('@');
        if (at == std::string::npos) return;
        if (!store
                 .AddEvent(row.take_id, static_cast<uint32_t>(std::stoul(item.substr(at + 1))),
                           item.substr(0, at))
                 .ok()) {
          return;
        }
        ++events_added_;
        start = stop + 1;
      }
    }
    applied_ = true;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    if (test::SampleBvhFiles().empty()) GTEST_SKIP() << "no sample corpus (MOGRA_SAMPLES)";
    ASSERT_TRUE(parse_error_.empty()) << parse_error_;
    ASSERT_TRUE(applied_) << "the corpus could not be imported or the label track applied";
    auto grammar = LoadGrammar(kSource + "/grammars/basketball.mg");
    ASSERT_TRUE(grammar.ok()) << grammar.error().message;
    grammar_ = std::make_unique<Grammar>(std::move(*grammar));
  }
  Library Open() {
    auto library = Library::Open(db_);
    EXPECT_TRUE(library.ok());
    return std::move(*library);
  }
  const TakeInfo* Take(const std::string& name) {
    for (const TakeInfo& t : infos_) {
      if (t.name == name) return &t;
    }
    return nullptr;
  }

  static test::TempDir* dir_;
  static std::string db_, parse_error_;
  static std::vector<TakeInfo> infos_;
  static std::vector<LabelRow> rows_;
  static size_t events_added_;
  static bool applied_;
  std::unique_ptr<Grammar> grammar_;
};
test::TempDir* CuratedLibrary::dir_ = nullptr;
std::string CuratedLibrary::db_, CuratedLibrary::parse_error_;
std::vector<TakeInfo> CuratedLibrary::infos_;
std::vector<LabelRow> CuratedLibrary::rows_;
size_t CuratedLibrary::events_added_ = 0;
bool CuratedLibrary::applied_ = false;

TEST_F(CuratedLibrary, LabelTrackAppliesCleanly) {
  EXPECT_GE(rows_.size(), 50u);
  std::set<std::string> ids;
  for (const LabelRow& row : rows_) {
    EXPECT_NE(grammar_->find_symbol(row.symbol), kNoSymbol)
        << "line " << row.line << ": " << row.symbol;
    EXPECT_TRUE(row.extras.count("note")) << "line " << row.line << " has no note";
    ASSERT_TRUE(row.extras.count("id")) << "line " << row.line;
    EXPECT_TRUE(ids.insert(row.extras.at("id")).second) << "duplicate id " << row.extras.at("id");
    // Events lie inside their clip; relations name rows that exist (checked below).
    if (auto e = row.extras.find("events"); e != row.extras.end()) {
      const uint32_t frame =
          static_cast<uint32_t>(std::stoul(e->second.substr(e->second.find('@') + 1)));
      EXPECT_GE(frame, row.first);
      EXPECT_LT(frame, row.end);
    }
  }
  for (const LabelRow& row : rows_) {
    if (auto r = row.extras.find("relations"); r != row.extras.end()) {
      EXPECT_TRUE(ids.count(r->second.substr(r->second.rfind('>') + 1))) << r->second;
    }
  }
  EXPECT_GE(events_added_, 8u);
}

TEST_F(CuratedLibrary, EveryTerminalHasAConfirmedClip) {
  Library library = Open();
  ClipStore store(library, "test");
  for (SymbolId s = 0; s < grammar_->terminal_count(); ++s) {
    ClipQuery query;
    query.symbol = grammar_->symbol_name(s);
    query.status = kConfirmed;
    auto clips = store.Find(query);
    ASSERT_TRUE(clips.ok());
    EXPECT_GE(clips->size(), 1u) << grammar_->symbol_name(s);
  }
}

TEST_F(CuratedLibrary, LoadsClipsForEveryTerminalWithConsistentLayout) {
  Library library = Open();
  ClipLibraryOptions options;
  options.character_take = "06_14";
  auto lib = LoadClipLibrary(library, *grammar_, options);
  ASSERT_TRUE(lib.ok()) << lib.error().message;
  for (const std::string& note : lib->notes) std::printf("note: %s\n", note.c_str());
  for (const auto& [id, why] : lib->excluded)
    std::printf("excluded clip:%lld: %s\n", static_cast<long long>(id), why.c_str());
  EXPECT_EQ(lib->character.joint_count(), 31u);
  EXPECT_NEAR(lib->frame_time, 1.0 / 30.0, 1e-12);
  ASSERT_EQ(lib->clips_of_symbol.size(), 17u);
  for (SymbolId s = 0; s < 17; ++s) {
    EXPECT_GE(lib->clips_of_symbol[s].size(), 1u) << grammar_->symbol_name(s);
    for (uint32_t c : lib->clips_of_symbol[s]) EXPECT_EQ(lib->clips[c].symbol, s);
  }
  EXPECT_EQ(FullClips(*lib) + lib->excluded.size(), rows_.size());
  const size_t n = lib->character.channel_count();
  size_t offset = 0;
  size_t variants = 0, mirrored = 0, borrowed = 0;
  for (const LibraryClip& clip : lib->clips) {
    if (clip.trimmed_from >= 0) {
      // A trimmed variant (idle, hold, guard) plays the first frames of its full clip.
      const LibraryClip& full = lib->clips[static_cast<size_t>(clip.trimmed_from)];
      EXPECT_TRUE(clip.symbol_name == "idle" || clip.symbol_name == "hold" ||
                  clip.symbol_name == "guard")
          << clip.symbol_name;
      EXPECT_EQ(clip.pose_offset, full.pose_offset);
      EXPECT_EQ(clip.clip_id, full.clip_id);
      EXPECT_EQ(clip.symbol, full.symbol);
      EXPECT_LT(clip.frames, full.frames);
      EXPECT_EQ(clip.frames % 2, 0u);
      ++variants;
      continue;
    }
    if (!clip.borrowed_from.empty()) {
      // guard also plays the idle clips: the same poses, clip id and length as an idle clip.
      EXPECT_EQ(clip.symbol_name, "guard");
      EXPECT_EQ(clip.borrowed_from, "idle");
      bool found = false;
      for (const LibraryClip& other : lib->clips) {
        found = found || (other.symbol_name == "idle" && other.trimmed_from < 0 &&
                          other.clip_id == clip.clip_id && other.pose_offset == clip.pose_offset &&
                          other.frames == clip.frames);
      }
      EXPECT_TRUE(found) << "clip:" << clip.clip_id;
      ++borrowed;
      continue;
    }
    if (clip.mirrored) {
      // guard mirrored: its own poses (after the captured clips'), as long as its original.
      EXPECT_EQ(clip.symbol_name, "guard");
      EXPECT_EQ(clip.pose_offset, offset);
      bool found = false;
      for (const LibraryClip& other : lib->clips) {
        found = found || (!other.mirrored && other.trimmed_from < 0 &&
                          other.borrowed_from.empty() && other.clip_id == clip.clip_id &&
                          other.frames == clip.frames && other.pose_offset != clip.pose_offset);
      }
      EXPECT_TRUE(found) << "clip:" << clip.clip_id;
      offset += clip.frames * n;
      ++mirrored;
      continue;
    }
    EXPECT_EQ(clip.pose_offset, offset);
    EXPECT_EQ(clip.index_row, -1);
    EXPECT_GE(clip.frames, 1u);
    EXPECT_EQ(clip.symbol_name, grammar_->symbol_name(clip.symbol));
    // Resampled duration: within one output frame of the clip's own.
    const LabelRow* row = nullptr;
    for (const LabelRow& r : rows_) {
      if (r.take_id == clip.take_id && r.first == clip.take_first) row = &r;
    }
    ASSERT_NE(row, nullptr);
    double source_time = 0;
    for (const TakeInfo& t : infos_) {
      if (t.id == clip.take_id) source_time = t.frame_time;
    }
    EXPECT_NEAR((clip.frames - 1) * lib->frame_time, (row->end - row->first - 1) * source_time,
                lib->frame_time);
    offset += clip.frames * n;
    for (float v : lib->frame(clip, clip.frames - 1)) ASSERT_TRUE(std::isfinite(v));
  }
  EXPECT_EQ(lib->channels.size(), offset);
  EXPECT_GT(variants, 0u);
  EXPECT_GT(mirrored, 0u);
  EXPECT_GT(borrowed, 0u);
}

TEST_F(CuratedLibrary, SameTopologyClipKeepsRotationsAndScalesTheRoot) {
  Library library = Open();
  ClipLibraryOptions options;
  options.character_take = "06_14";
  auto lib = LoadClipLibrary(library, *grammar_, options);
  ASSERT_TRUE(lib.ok()) << lib.error().message;
  const TakeInfo* run = Take("102_08");
  ASSERT_NE(run, nullptr);
  const LibraryClip* clip = nullptr;
  for (const LibraryClip& c : lib->clips) {
    if (c.take_id == run->id) clip = &c;
  }
  ASSERT_NE(clip, nullptr);
  auto take = library.LoadTake(run->id);
  ASSERT_TRUE(take.ok());
  auto leg = [](const Skeleton& s) {
    auto feet = FindFootJoints(s);
    double total = 0;
    for (const LegJoints* l : {&feet->left, &feet->right}) {
      for (int32_t j = l->foot; j != l->hip; j = s.parent(static_cast<uint32_t>(j))) {
        total += glm::length(glm::dvec3(s.offset(static_cast<uint32_t>(j))));
      }
    }
    return total / 2;
  };
  const double ratio = leg(lib->character) / leg(take->skeleton);
  EXPECT_GT(std::abs(ratio - 1.0), 0.02) << "the performers should differ in size";
  for (uint32_t f = 0; f < clip->frames; ++f) {
    const auto src = take->motion.frame(clip->take_first + 4 * f);  // 120 fps → 30 fps
    const auto dst = lib->frame(*clip, f);
    for (uint32_t c = 0; c < lib->character.channel_count(); ++c) {
      if (IsPosition(lib->character.ChannelTypeAt(c))) {
        EXPECT_NEAR(dst[c], src[c] * ratio, 1e-4)
            << "frame " << f << " " << lib->character.ChannelName(c);
      } else {
        // Same rotation (channels may be unwrapped by multiples of 360°).
        EXPECT_NEAR(std::remainder(dst[c] - src[c], 360.0), 0.0, 1e-3)
            << lib->character.ChannelName(c);
      }
    }
  }
}

TEST_F(CuratedLibrary, OtherTopologiesWithoutAJointMapAreExcludedWithAReason) {
  Library library = Open();
  ClipLibraryOptions options;
  options.character_take = "06_14";
  options.use_builtin_joint_maps = false;
  auto lib = LoadClipLibrary(library, *grammar_, options);
  ASSERT_TRUE(lib.ok()) << lib.error().message;
  ASSERT_FALSE(lib->excluded.empty());
  std::set<int64_t> excluded;
  for (const auto& [id, why] : lib->excluded) {
    EXPECT_NE(why.find("no joint map"), std::string::npos) << why;
    excluded.insert(id);
  }
  for (const LibraryClip& c : lib->clips) {
    for (const TakeInfo& t : infos_) {
      if (t.id == c.take_id) {
        EXPECT_TRUE(t.name.rfind("dataset-1_", 0) != 0 && t.name.rfind("131_", 0) != 0) << t.name;
      }
    }
  }
  EXPECT_EQ(FullClips(*lib) + excluded.size(), rows_.size());
}

TEST_F(CuratedLibrary, EventsLandInsideTheirClipsAfterResampling) {
  Library library = Open();
  ClipLibraryOptions options;
  options.character_take = "06_14";
  auto lib = LoadClipLibrary(library, *grammar_, options);
  ASSERT_TRUE(lib.ok()) << lib.error().message;
  size_t releases = 0, catches = 0;
  for (const LibraryClip& clip : lib->clips) {
    for (const LibraryEvent& e : clip.events) {
      EXPECT_LT(e.frame, clip.frames);
      releases += e.kind == "release";
      catches += e.kind == "catch";
    }
    if (clip.symbol_name == "shoot") {
      // 06_14 release at take frame 282, clip from 252, 120 → 30 fps: (282 - 252) / 4 = 7.5 → 8.
      ASSERT_EQ(clip.events.size(), 1u);
      EXPECT_EQ(clip.events[0].frame, 8u);
    }
    if (clip.symbol_name == "pass" || clip.symbol_name == "shoot" || clip.symbol_name == "layup") {
      EXPECT_TRUE(std::any_of(clip.events.begin(), clip.events.end(),
                              [](auto& e) { return e.kind == "release"; }))
          << "clip:" << clip.clip_id;
    }
  }
  EXPECT_GE(releases, 5u);
  EXPECT_GE(catches, 3u);
}

// Retargeted clips (Bandai through the bone-direction map, CMU 131 through the renaming map)
// stand on the ground like the character's own clips: the lower ankle's height stays close to
// the one in the character's own walking.
TEST_F(CuratedLibrary, RetargetedClipsKeepTheirFeetOnTheGround) {
  Library library = Open();
  ClipLibraryOptions options;
  options.character_take = "06_14";
  auto lib = LoadClipLibrary(library, *grammar_, options);
  ASSERT_TRUE(lib.ok()) << lib.error().message;
  auto feet = FindFootJoints(lib->character);
  ASSERT_TRUE(feet.ok());
  std::vector<glm::vec3> p(lib->character.joint_count());
  std::vector<glm::quat> r(lib->character.joint_count());
  std::map<std::string, std::pair<double, double>> by_source;  // source → (min, max) lowest ankle
  for (const LibraryClip& clip : lib->clips) {
    if (clip.symbol_name != "walk" && clip.symbol_name != "run" && clip.symbol_name != "dribble")
      continue;
    std::string source = "cmu";
    for (const TakeInfo& t : infos_) {
      if (t.id == clip.take_id && t.name.rfind("dataset-1_", 0) == 0) source = "bandai";
      if (t.id == clip.take_id && t.name.rfind("131_", 0) == 0) source = "cmu-3dsmax";
    }
    auto& [lo, hi] = by_source.try_emplace(source, 1e9, -1e9).first->second;
    for (uint32_t f = 0; f < clip.frames; ++f) {
      ComputeGlobalPose(lib->character, lib->frame(clip, f), p, r);
      const double low = std::min(p[static_cast<uint32_t>(feet->left.foot)].y,
                                  p[static_cast<uint32_t>(feet->right.foot)].y);
      lo = std::min(lo, low);
      hi = std::max(hi, low);
      // The head stays above the pelvis: no upside-down or folded bodies.
      EXPECT_GT(p[static_cast<uint32_t>(lib->character.FindJoint("Head"))].y,
                p[static_cast<uint32_t>(feet->pelvis)].y + 0.2)
          << "clip:" << clip.clip_id << " frame " << f;
    }
  }
  for (const auto& [source, range] : by_source) {
    std::printf("%s: lowest ankle %.3f .. %.3f m\n", source.c_str(), range.first, range.second);
  }
  ASSERT_TRUE(by_source.count("cmu") && by_source.count("bandai") && by_source.count("cmu-3dsmax"));
  for (const auto& [source, range] : by_source) {
    EXPECT_NEAR(range.first, by_source["cmu"].first, 0.06) << source;
    EXPECT_LT(range.second, 0.35) << source;
  }
}

// A skeleton of another dialect (CMU 06_14 renamed joint by joint into Daz Genesis 8 names, with
// nothing else changed) is retargeted onto the CMU character through the map between the two
// dialects, with no map given: its clip reproduces the original clip's pelvis-relative hands
// and head, and its feet up to what the joints Daz has no name for carry.
TEST(ClipLibrary, AnotherDialectRetargetsThroughItsDialectMap) {
  auto cmu = test::LoadTake(test::SamplePath("cmu/06_14.bvh"));
  if (!cmu.ok()) GTEST_SKIP() << "sample missing: cmu/06_14.bvh";
  const JointDialect& daz = *JointNaming::Builtin().Find("daz-genesis");
  const auto match = JointNaming::Builtin().Identify(cmu->skeleton);
  ASSERT_TRUE(match.has_value());
  RawSkeleton raw = cmu->skeleton.ToRaw();
  for (const auto& [part, name] : daz.joints) {
    for (const Side side : {Side::kLeft, Side::kRight}) {
      const Side named = IsSided(part) ? side : Side::kNone;
      const int32_t j = match->joint(part, named);
      if (j >= 0) raw.joints[static_cast<size_t>(j)].name = ExpandDialectName(daz, name, named);
    }
  }
  auto renamed = Skeleton::Build(raw);
  ASSERT_TRUE(renamed.ok());
  test::TempDir dir;
  const std::string path = (dir / "two.mogra").string(), mogra = test::MograBinary();
  ASSERT_TRUE(WriteBvhFile((dir / "daz_06_14.bvh").string(), *renamed, cmu->motion,
                           cmu->units.metres_per_unit)
                  .ok());
  ASSERT_EQ(std::system((mogra + " init " + path + " > /dev/null").c_str()), 0);
  for (const std::string& file :
       {test::SamplePath("cmu/06_14.bvh").string(), (dir / "daz_06_14.bvh").string()}) {
    ASSERT_EQ(std::system((mogra + " --db " + path + " import " + file + " > /dev/null").c_str()),
              0);
  }
  auto grammar = LoadGrammar(kSource + "/grammars/basketball.mg");
  ASSERT_TRUE(grammar.ok());
  auto library = Library::Open(path);
  ASSERT_TRUE(library.ok());
  auto takes = library->ListTakes();
  ASSERT_TRUE(takes.ok() && takes->size() == 2);
  ClipStore store(*library, "test");
  for (const TakeRecord& take : *takes) {
    NewClip clip;
    clip.take_id = take.id;
    clip.first = 4;
    clip.end = 79;
    clip.symbol = "dribble";
    clip.status = kConfirmed;
    ASSERT_TRUE(store.Add(clip).ok());
  }
  ClipLibraryOptions options;
  options.character_take = "06_14";
  options.trim_symbols.clear();
  auto lib = LoadClipLibrary(*library, *grammar, options);
  ASSERT_TRUE(lib.ok()) << lib.error().message;
  ASSERT_EQ(lib->clips.size(), 2u);
  ASSERT_TRUE(lib->excluded.empty()) << lib->excluded.front().second;
  EXPECT_TRUE(std::any_of(lib->notes.begin(), lib->notes.end(), [](const std::string& note) {
    return note.find("joint map 'dialect:daz-genesis' (23 of 31") != std::string::npos;
  }));
  auto body = FindBodyJoints(lib->character);
  ASSERT_TRUE(body.ok());
  const KeyJoints& key = body->key;
  const uint32_t n = lib->character.joint_count();
  std::vector<glm::vec3> a(n), b(n);
  std::vector<glm::quat> ra(n), rb(n);
  const int32_t joints[] = {key.left_foot, key.right_foot, key.left_hand, key.right_hand, key.head};
  float worst[5] = {0, 0, 0, 0, 0};
  for (uint32_t f = 0; f < lib->clips[0].frames; ++f) {
    ComputeGlobalPose(lib->character, lib->frame(lib->clips[0], f), a, ra);
    ComputeGlobalPose(lib->character, lib->frame(lib->clips[1], f), b, rb);
    for (int i = 0; i < 5; ++i) {
      const auto j = static_cast<uint32_t>(joints[i]);
      const glm::vec3 da = a[j] - a[static_cast<uint32_t>(key.pelvis)];
      const glm::vec3 db = b[j] - b[static_cast<uint32_t>(key.pelvis)];
      worst[i] = std::max(worst[i], glm::length(da - db));
    }
  }
  std::printf(
      "Daz Genesis → CMU, worst pelvis-relative difference (m): feet %.4f %.4f, hands "
      "%.4f %.4f, head %.4f\n",
      worst[0], worst[1], worst[2], worst[3], worst[4]);
  // Hands and head to the millimetre. The feet hang from CMU's LHipJoint/RHipJoint, which Daz
  // does not name: unmapped, they keep their rest rotation while 06_14 turns them, which moves
  // the thigh root (measured: left 4.4 cm, right 0.7 cm).
  for (int i = 0; i < 2; ++i) EXPECT_LT(worst[i], 0.05f);
  for (int i = 2; i < 5; ++i) EXPECT_LT(worst[i], 0.001f);
}

}  // namespace
}  // namespace mogra
