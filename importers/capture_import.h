// One entry point for every capture format mogra imports: BVH, glTF (.glb, .gltf) and FBX.
//
// The format comes from the file's first bytes when they say it ("glTF" is a GLB, "Kaydara FBX
// Binary" a binary FBX, "HIERARCHY" a BVH), else from its extension (.bvh, .gltf, .glb, .fbx, any
// case). Each format's reader does the rest: importers/bvh_import.h, gltf_import.h, fbx_import.h.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "core/take.h"
#include "importers/bvh_reader.h"

namespace mogra {

enum class CaptureFormat { kBvh, kGltf, kGlb, kFbx };

// "bvh", "gltf", "glb", "fbx": the catalog's takes.format.
std::string_view CaptureFormatName(CaptureFormat format);

// Whether a directory listing should pick up `path` (its extension is one of the four).
bool IsCapturePath(const std::string& path);

// The format of a file from its contents, then its extension; nullopt when neither says.
std::optional<CaptureFormat> DetectCaptureFormat(std::string_view bytes, const std::string& path);

struct CaptureImportOptions {
  BvhReadOptions bvh;                     // --lenient (BVH only)
  std::optional<double> metres_per_unit;  // --scale: the file's unit, for every format
  std::optional<double> fps;              // --fps: resampling rate of glTF and FBX animations
};

struct CaptureFile {
  CaptureFormat format = CaptureFormat::kBvh;
  std::vector<Take> takes;
  // What the reader accepted or approximated (BVH: --lenient's warnings with their line; glTF,
  // FBX: a non-uniform scale, a renamed joint…, line 0), recorded with every take of the file.
  std::vector<BvhWarning> warnings;
};

// `bytes` are the whole file (a BVH is parsed in place and cleared); `path` names it in messages
// and, for a .gltf, locates its external buffers.
Result<CaptureFile> ImportCapture(std::string&& bytes, const std::string& path,
                                  const CaptureImportOptions& options = {});

}  // namespace mogra
