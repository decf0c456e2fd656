// The FBX preflight (importers/fbx_preflight.h): what assimp would read without bound is refused
// with its location, and real files pass. Binary files are built here record by record.
#include "importers/fbx_preflight.h"

#include <gtest/gtest.h>
#include <libdeflate.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "importers/fbx_import.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

constexpr int64_t kTicksPerSecond = 46186158000;  // FBX time

std::span<const unsigned char> Bytes(const std::string& s) {
  return {reinterpret_cast<const unsigned char*>(s.data()), s.size()};
}

template <class T>
void Append(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// Binary FBX 7.4 (32-bit record words).
struct Record {
  std::string name;
  std::string properties;  // encoded, see the functions below
  uint32_t property_count = 0;
  std::vector<Record> children;
};

std::string Long(int64_t v) {
  std::string p = "L";
  Append(p, v);
  return p;
}

std::string String(const std::string& s) {
  std::string p = "S";
  Append(p, static_cast<uint32_t>(s.size()));
  return p + s;
}

template <class T>
std::string Array(char type, const std::vector<T>& values, bool compress = false) {
  std::string raw(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  std::string stored = raw;
  if (compress) {
    libdeflate_compressor* c = libdeflate_alloc_compressor(6);
    stored.resize(libdeflate_zlib_compress_bound(c, raw.size()));
    stored.resize(
        libdeflate_zlib_compress(c, raw.data(), raw.size(), stored.data(), stored.size()));
    libdeflate_free_compressor(c);
  }
  std::string p(1, type);
  Append(p, static_cast<uint32_t>(values.size()));
  Append(p, static_cast<uint32_t>(compress ? 1 : 0));
  Append(p, static_cast<uint32_t>(stored.size()));
  return p + stored;
}

void Write(std::string& out, const Record& r) {
  const size_t start = out.size();
  out.append(12, '\0');
  out += static_cast<char>(r.name.size());
  out += r.name;
  out += r.properties;
  if (!r.children.empty()) {
    for (const Record& child : r.children) Write(out, child);
    out.append(13, '\0');
  }
  const auto end = static_cast<uint32_t>(out.size());
  const auto bytes = static_cast<uint32_t>(r.properties.size());
  std::memcpy(out.data() + start, &end, 4);
  std::memcpy(out.data() + start + 4, &r.property_count, 4);
  std::memcpy(out.data() + start + 8, &bytes, 4);
}

std::string BinaryFbx(const std::vector<Record>& top) {
  std::string out("Kaydara FBX Binary  \0\x1a\0", 23);
  Append(out, uint32_t{7400});
  for (const Record& r : top) Write(out, r);
  out.append(13, '\0');
  return out;
}

// A stack's Properties70, with LocalStart and LocalStop when `window`.
Record Stack(std::optional<FbxTimeWindow> window) {
  Record properties{"Properties70", "", 0, {}};
  if (window) {
    const std::string time = String("KTime") + String("Time") + String("");
    properties.children = {{"P", String("LocalStart") + time + Long(window->first), 5, {}},
                           {"P", String("LocalStop") + time + Long(window->last), 5, {}}};
  }
  return {"AnimationStack", Long(9) + String("AnimStack::Take"), 2, {properties}};
}

// Objects { AnimationCurve 7 { KeyTime, KeyValueFloat }, AnimationStack 9 }, connected once.
std::string CurveFile(const std::vector<int64_t>& times, const std::vector<float>& values,
                      bool compress = false,
                      std::optional<FbxTimeWindow> window = FbxTimeWindow{0, kTicksPerSecond}) {
  Record curve{"AnimationCurve",
               Long(7) + String("AnimCurve::"),
               2,
               {{"KeyTime", Array('l', times, compress), 1, {}},
                {"KeyValueFloat", Array('f', values, compress), 1, {}}}};
  Record objects{"Objects", "", 0, {curve, Stack(window)}};
  Record connections{"Connections", "", 0, {{"C", String("OP") + Long(7) + Long(8), 3, {}}}};
  return BinaryFbx({objects, connections});
}

constexpr FbxTimeWindow kEveryTime{std::numeric_limits<int64_t>::min(),
                                   std::numeric_limits<int64_t>::max()};

uint64_t Inserted(std::vector<int64_t> times, std::vector<float> values,
                  FbxTimeWindow window = kEveryTime, uint64_t budget = 1000) {
  return FbxInterpolatedRotationKeys(times, values, window, budget).count;
}

TEST(FbxPreflight, InsertedRotationKeysFollowAssimp) {
  // 0 → 360 degrees in a second: assimp inserts keys near 179 and 358.
  EXPECT_EQ(Inserted({0, kTicksPerSecond}, {0, 360}), 2u);
  EXPECT_EQ(Inserted({0, kTicksPerSecond}, {0, 170}), 0u);
  // A step that rounds to no tick, and a value too large for 179 to change it: no end.
  EXPECT_EQ(Inserted({0, 1}, {0, 1e30f}), 1001u);
  EXPECT_EQ(Inserted({0, kTicksPerSecond}, {1e10f, 1e10f + 2048.0f}), 1001u);
  // A fall of 180.9 between two keys at 120 fps (a real capture, cmu-3dsmax 131_01): one key.
  EXPECT_EQ(Inserted({0, kTicksPerSecond / 120}, {43.0f, -137.9f}), 1u);
  // A stalled step ends the loop at once when its key lies outside the stack's window.
  const FbxInsertedKeys stalled = FbxInterpolatedRotationKeys(
      std::vector<int64_t>{0, kTicksPerSecond / 30, kTicksPerSecond / 15},
      std::vector<float>{0, 10, 1e30f}, kEveryTime, 1000);
  EXPECT_EQ(stalled.count, 1001u);
  EXPECT_EQ(stalled.at_key, 2u);
  EXPECT_EQ(Inserted({0, 1}, {0, 1e30f}, FbxTimeWindow{kTicksPerSecond, 2 * kTicksPerSecond}), 0u);
}

TEST(FbxPreflight, AnOrdinaryCurvePasses) {
  const std::string file = CurveFile({0, kTicksPerSecond / 30, kTicksPerSecond / 15}, {0, 90, 400});
  EXPECT_TRUE(PreflightFbx(Bytes(file), "walk.fbx").ok());
  const std::string packed =
      CurveFile({0, kTicksPerSecond / 30, kTicksPerSecond / 15}, {0, 90, 400}, true);
  EXPECT_TRUE(PreflightFbx(Bytes(packed), "walk.fbx").ok());
  // A curve without keys (mogra_fuzz_fbx, under UBSan: an empty array's buffer reached memcpy).
  EXPECT_TRUE(PreflightFbx(Bytes(CurveFile({}, {})), "empty.fbx").ok());
  EXPECT_TRUE(PreflightFbx(Bytes(CurveFile({}, {}, true)), "empty.fbx").ok());
}

TEST(FbxPreflight, ACurveWithoutEndIsRefusedWithItsOffset) {
  for (const bool compress : {false, true}) {
    const std::string file = CurveFile({0, kTicksPerSecond / 30}, {0, -1.7e38f}, compress);
    const Status status = PreflightFbx(Bytes(file), "spin.fbx");
    ASSERT_FALSE(status.ok());
    EXPECT_NE(status.error().message.find("spin.fbx: byte 47: AnimationCurve 7: between keys 0 "
                                          "and 1 its value goes from 0 to -1.69999998e+38"),
              std::string::npos)
        << status.error().message;
  }
}

// A stalled curve is harmless when its keys lie outside the stack's window, and when there is no
// stack (assimp then converts no curve); a stack without LocalStart and LocalStop converts every
// time.
TEST(FbxPreflight, TheStacksWindowDecides) {
  const std::vector<int64_t> times{0, 1};
  const std::vector<float> values{0, 1e30f};
  const FbxTimeWindow later{kTicksPerSecond, 2 * kTicksPerSecond};
  EXPECT_TRUE(PreflightFbx(Bytes(CurveFile(times, values, false, later)), "stall.fbx").ok());
  const Status status = PreflightFbx(Bytes(CurveFile(times, values, false, {})), "stall.fbx");
  ASSERT_FALSE(status.ok());
  EXPECT_NE(
      status.error().message.find("between keys 0 and 1 its value goes from 0 to 1.00000002e+30"),
      std::string::npos)
      << status.error().message;
  Record curve{
      "AnimationCurve",
      Long(7),
      1,
      {{"KeyTime", Array('l', times), 1, {}}, {"KeyValueFloat", Array('f', values), 1, {}}}};
  EXPECT_TRUE(PreflightFbx(Bytes(BinaryFbx({{"Objects", "", 0, {curve}}})), "stall.fbx").ok());
}

TEST(FbxPreflight, ACompressedArrayClaimingTooMuchIsRefused) {
  std::string array = Array('d', std::vector<double>(64, 0.0), true);
  const uint32_t claimed = 1u << 28;  // 2 GB of doubles from a few bytes
  std::memcpy(array.data() + 1, &claimed, 4);
  const std::string file = BinaryFbx({{"Objects", "", 0, {{"Vertices", array, 1, {}}}}});
  const Status status = PreflightFbx(Bytes(file), "bomb.fbx");
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("more than deflate can hold"), std::string::npos)
      << status.error().message;
}

TEST(FbxPreflight, RecordsOutsideTheirParentAreRefused) {
  std::string file = CurveFile({0, 1}, {0, 1});
  const uint32_t past = static_cast<uint32_t>(file.size()) + 100;
  std::memcpy(file.data() + 27, &past, 4);  // Objects ends past the file
  const Status status = PreflightFbx(Bytes(file), "cut.fbx");
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("cut.fbx: byte 27: the record ends at byte"),
            std::string::npos)
      << status.error().message;
  // Every cut of a valid file is refused or passes; none is read past its end (ASan).
  const std::string whole = CurveFile({0, 1, 2}, {0, 10, 20});
  for (size_t n = 0; n < whole.size(); ++n) {
    (void)PreflightFbx(Bytes(whole.substr(0, n)), "cut.fbx");
  }
}

TEST(FbxPreflight, AsciiCurvesAndArrayCounts) {
  const std::string good =
      "; FBX 7.4.0 project file\n"
      "Objects:  {\n"
      "\tAnimationCurve: 7, \"AnimCurve::\", \"\" {\n"
      "\t\tKeyTime: *2 {\n\t\t\ta: 0,1539538600\n\t\t}\n"
      "\t\tKeyValueFloat: *2 {\n\t\t\ta: 0,90 ; a comment: KeyTime: *9999999999\n\t\t}\n"
      "\t}\n"
      "\tAnimationStack: 9, \"AnimStack::Take\", \"\" {\n"
      "\t\tProperties70:  {\n"
      "\t\t\tP: \"LocalStart\", \"KTime\", \"Time\", \"\",0\n"
      "\t\t\tP: \"LocalStop\", \"KTime\", \"Time\", \"\",1539538600\n"
      "\t\t}\n"
      "\t}\n"
      "}\n"
      "Connections:  {\n\tC: \"OP\",7,8, \"d|X\"\n}\n";
  EXPECT_TRUE(PreflightFbx(Bytes(good), "walk.fbx").ok());

  std::string spin = good;
  spin.replace(spin.find("0,90"), 4, "0,1e30");
  Status status = PreflightFbx(Bytes(spin), "spin.fbx");
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("spin.fbx: line 3: AnimationCurve 7:"), std::string::npos)
      << status.error().message;

  std::string claim = good;
  claim.replace(claim.find("*2"), 2, "*4000000000");
  status = PreflightFbx(Bytes(claim), "claim.fbx");
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("claim.fbx: line 4: an array claims 4000000000 elements"),
            std::string::npos)
      << status.error().message;

  std::string junk = good;
  junk.replace(junk.find("*2"), 2, "*x2");
  status = PreflightFbx(Bytes(junk), "junk.fbx");
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find(
                "junk.fbx: line 4: expected an array's element count after '*', found 'x2'"),
            std::string::npos)
      << status.error().message;

  status = PreflightFbx(Bytes(std::string("Objects: {\n")), "open.fbx");
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("open.fbx: line 1: this '{' is never closed"),
            std::string::npos)
      << status.error().message;

  std::string deep;
  for (int i = 0; i < 100; ++i) deep += "K: {";
  status = PreflightFbx(Bytes(deep), "deep.fbx");
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("nest deeper than 64"), std::string::npos);
}

// The seeds (Blender's exports) pass, and the file mogra_fuzz_fbx found assimp growing a key list
// without end in is refused before assimp reads it, by ImportFbx itself.
TEST(FbxPreflight, RealFilesAndTheFuzzFinding) {
  const std::filesystem::path source(MOGRA_SOURCE_DIR);
  for (const char* seed : {"rig.fbx", "rig-rest.fbx", "rig-scaled.fbx"}) {
    const std::string bytes = test::ReadTextFile(source / "fuzz/seeds/fbx" / seed);
    const Status status = PreflightFbx(Bytes(bytes), seed);
    EXPECT_TRUE(status.ok()) << seed << ": " << (status.ok() ? "" : status.error().message);
  }
  const std::string finding =
      test::ReadTextFile(source / "tests/fuzz/fbx/assimp-rotation-keys-without-end.fbx");
  const auto takes = ImportFbx(Bytes(finding), "finding.fbx");
  ASSERT_FALSE(takes.ok());
  EXPECT_NE(takes.error().message.find("finding.fbx: byte 24107: AnimationCurve"),
            std::string::npos)
      << takes.error().message;
}

}  // namespace
}  // namespace mogra
