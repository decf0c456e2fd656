#include "importers/capture_import.h"

#include <filesystem>
#include <span>

#include "core/text.h"
#include "importers/bvh_import.h"
#include "importers/fbx_import.h"
#include "importers/gltf_import.h"

namespace mogra {
namespace {

std::optional<CaptureFormat> FormatOfExtension(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (EqualsIgnoreCase(extension, ".bvh")) return CaptureFormat::kBvh;
  if (EqualsIgnoreCase(extension, ".gltf")) return CaptureFormat::kGltf;
  if (EqualsIgnoreCase(extension, ".glb")) return CaptureFormat::kGlb;
  if (EqualsIgnoreCase(extension, ".fbx")) return CaptureFormat::kFbx;
  return std::nullopt;
}

bool StartsWith(std::string_view bytes, std::string_view prefix) {
  return bytes.substr(0, prefix.size()) == prefix;
}

}  // namespace

std::string_view CaptureFormatName(CaptureFormat format) {
  switch (format) {
    case CaptureFormat::kBvh:
      return "bvh";
    case CaptureFormat::kGltf:
      return "gltf";
    case CaptureFormat::kGlb:
      return "glb";
    case CaptureFormat::kFbx:
      return "fbx";
  }
  return "bvh";
}

bool IsCapturePath(const std::string& path) {
  return FormatOfExtension(path).has_value();
}

std::optional<CaptureFormat> DetectCaptureFormat(std::string_view bytes, const std::string& path) {
  if (StartsWith(bytes, "glTF")) return CaptureFormat::kGlb;
  if (StartsWith(bytes, "Kaydara FBX Binary")) return CaptureFormat::kFbx;
  std::string_view text = bytes;
  if (StartsWith(text, "\xEF\xBB\xBF")) text.remove_prefix(3);
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t' || text.front() == '\r' ||
                           text.front() == '\n'))
    text.remove_prefix(1);
  if (text.size() >= 9 && EqualsIgnoreCase(text.substr(0, 9), "HIERARCHY"))
    return CaptureFormat::kBvh;
  return FormatOfExtension(path);
}

Result<CaptureFile> ImportCapture(std::string&& bytes, const std::string& path,
                                  const CaptureImportOptions& options) {
  const auto format = DetectCaptureFormat(bytes, path);
  if (!format) {
    return MakeError(ErrorCode::kUnsupported,
                     path + ": not a capture file mogra reads (BVH, glTF .glb/.gltf, FBX)");
  }
  CaptureFile out;
  out.format = *format;
  const std::string stem = std::filesystem::path(path).stem().string();
  if (*format == CaptureFormat::kBvh) {
    auto raw = ParseBvh(bytes, path, options.bvh);
    if (!raw) return raw.error();
    out.warnings = raw->warnings;
    bytes.clear();
    bytes.shrink_to_fit();
    BvhImportOptions build_options;
    build_options.metres_per_unit = options.metres_per_unit;
    auto takes = BuildTakes(std::move(*raw), stem, build_options);
    if (!takes) return MakeError(takes.error().code, path + ": " + takes.error().message);
    out.takes = std::move(*takes);
    return out;
  }
  const std::span<const unsigned char> data(reinterpret_cast<const unsigned char*>(bytes.data()),
                                            bytes.size());
  Result<std::vector<Take>> takes = std::vector<Take>{};
  if (*format == CaptureFormat::kFbx) {
    FbxImportOptions fbx;
    fbx.fps = options.fps;
    fbx.metres_per_unit = options.metres_per_unit;
    takes = ImportFbx(data, path, fbx);
  } else {
    GltfImportOptions gltf;
    gltf.fps = options.fps;
    gltf.metres_per_unit = options.metres_per_unit;
    takes = ImportGltf(data, path, gltf);
    // A .gltf extension on a binary file, or the reverse, is still read by its contents.
    out.format = LooksLikeGlb(data) ? CaptureFormat::kGlb : CaptureFormat::kGltf;
  }
  if (!takes) return takes.error();
  out.takes = std::move(*takes);
  if (!out.takes.empty()) {
    for (const std::string& warning : out.takes.front().warnings)
      out.warnings.push_back({0, warning});
  }
  return out;
}

}  // namespace mogra
