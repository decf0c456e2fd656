// A pass over an FBX file's bytes, before assimp reads it, that refuses the files Debian's
// assimp (5.2) would read without bound in memory or time.
//
// assimp trusts three things in a file that a malformed (or hostile) one can make arbitrarily
// large, and mogra_fuzz_fbx found each:
//   - a binary array's element count: a zlib-compressed array is allocated at its claimed size
//     before it is inflated, so a few bytes can claim 4 GB;
//   - an ASCII array's "*N": assimp reserves N elements before it reads one;
//   - the keys of an animation curve. Wherever consecutive values of a rotation curve differ by
//     180 degrees or more, assimp's FBXConverter (GetRotationKeyframeList) inserts a key every
//     179 degrees, until it comes within 180 of the later value or leaves the animation stack's
//     time window. With a huge value, or keys too close in time for the step to reach a whole
//     tick, a step is zero ticks and changes nothing: the loop never ends inside the window, and
//     the key list grows until memory runs out.
//
// The pass walks the file as assimp's tokenizer does (binary: node records; ASCII: keys, data,
// braces, comments) and refuses, with the byte offset (binary) or line (ASCII):
//   - a record or scope that does not fit in its parent, nesting deeper than kFbxMaxDepth, an
//     unknown binary property type;
//   - a binary array whose size disagrees with its stored length, or which claims more than
//     deflate's largest ratio (1032:1) allows; an ASCII "*N" larger than the rest of the file;
//   - animation curves whose interpolated keys, counted by replaying assimp's recurrence in the
//     widest time window an animation stack converts them in (and once for each connection that
//     uses the curve), exceed kFbxMaxInterpolatedKeys in all.
// What passes is bounded: assimp's arrays by 1032 times the file's size, its inserted keys by
// kFbxMaxInterpolatedKeys. The pass itself allocates only the curves' keys and values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "core/result.h"

namespace mogra {

inline constexpr size_t kFbxMaxDepth = 64;
inline constexpr uint64_t kFbxMaxInterpolatedKeys = uint64_t{1} << 20;

// `bytes` are the file's contents; `path` names it in messages. OK when assimp may read it.
Status PreflightFbx(std::span<const unsigned char> bytes, const std::string& path);

// The times (FBX ticks, 46186158000 per second) inside which assimp keeps the keys it inserts.
struct FbxTimeWindow {
  int64_t first = 0;
  int64_t last = 0;
};

// How many keys assimp 5.2 inserts into one rotation curve (keys in FBX ticks, values in
// degrees) converted in `window`, and at which key (the index of the later of the two keys it
// inserts between) it passed `budget`, where it stopped counting.
struct FbxInsertedKeys {
  uint64_t count = 0;
  size_t at_key = 0;
};
FbxInsertedKeys FbxInterpolatedRotationKeys(std::span<const int64_t> times,
                                            std::span<const float> values, FbxTimeWindow window,
                                            uint64_t budget);

}  // namespace mogra
