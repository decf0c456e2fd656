#include "db/take_store.h"

#include "db/exr_memory_stream.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <algorithm>
#include <cstring>
#include <exception>

namespace mogra {
namespace {

constexpr const char* kFrameTime = "mogra.frameTime";
constexpr const char* kUnitScale = "mogra.unitScale";
constexpr const char* kSourceSha = "mogra.sourceSha256";
constexpr const char* kSkeleton = "mogra.skeleton";

Imf::Header MakeHeader(const Skeleton& skeleton, const Motion& motion, const TakeFileHeader& info,
                       int zip_level) {
  const int height = static_cast<int>(motion.frame_count());
  Imf::Header header(1, height);  // one pixel wide, one scanline per frame
  header.compression() = Imf::ZIP_COMPRESSION;
  header.zipCompressionLevel() = zip_level;
  for (uint32_t c = 0; c < skeleton.channel_count(); ++c) {
    header.channels().insert(skeleton.ChannelName(c), Imf::Channel(Imf::FLOAT));
  }
  header.insert(kFrameTime, Imf::DoubleAttribute(info.frame_time));
  header.insert(kUnitScale, Imf::DoubleAttribute(info.unit_scale));
  header.insert(kSourceSha, Imf::StringAttribute(info.source_sha256));
  header.insert(kSkeleton, Imf::StringAttribute(info.skeleton_json));
  return header;
}

// Slices of `base` for every channel: pixel (0, y) of column c lives at base + y * stride + c.
// `base` may point before the caller's buffer (OpenEXR addresses by absolute scanline).
Imf::FrameBuffer MakeFrameBuffer(const Skeleton& skeleton, char* base) {
  Imf::FrameBuffer frame_buffer;
  const size_t stride = sizeof(float) * skeleton.channel_count();
  for (uint32_t c = 0; c < skeleton.channel_count(); ++c) {
    frame_buffer.insert(skeleton.ChannelName(c),
                        Imf::Slice(Imf::FLOAT, base + c * sizeof(float), stride, stride));
  }
  return frame_buffer;
}

Error ExrError(const std::string& what, const std::exception& e) {
  return MakeError(ErrorCode::kIo, what + ": " + e.what());
}

}  // namespace

Result<std::string> EncodeTakeExr(const Skeleton& skeleton, const Motion& motion,
                                  const TakeFileHeader& header, int zip_level) {
  if (motion.channel_count() != skeleton.channel_count() || motion.frame_count() == 0) {
    return MakeError(ErrorCode::kInternal, "motion does not match its skeleton");
  }
  std::string encoded;
  // Float data barely compresses in this layout: the raw size plus the header is a tight bound.
  encoded.reserve(motion.values().size_bytes() + header.skeleton_json.size() + 64 * 1024);
  try {
    ExrMemoryOStream stream(encoded);
    Imf::OutputFile file(stream, MakeHeader(skeleton, motion, header, zip_level));
    // OpenEXR only reads through the frame buffer when writing.
    char* base = const_cast<char*>(reinterpret_cast<const char*>(motion.values().data()));
    file.setFrameBuffer(MakeFrameBuffer(skeleton, base));
    file.writePixels(static_cast<int>(motion.frame_count()));
  } catch (const std::exception& e) {
    return ExrError("cannot encode the take as OpenEXR", e);
  }
  return encoded;
}

Result<TakeFileInfo> ReadTakeExrInfo(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    TakeFileInfo info;
    const auto* frame_time = header.findTypedAttribute<Imf::DoubleAttribute>(kFrameTime);
    const auto* unit_scale = header.findTypedAttribute<Imf::DoubleAttribute>(kUnitScale);
    const auto* sha = header.findTypedAttribute<Imf::StringAttribute>(kSourceSha);
    const auto* skeleton = header.findTypedAttribute<Imf::StringAttribute>(kSkeleton);
    if (!frame_time || !unit_scale || !sha || !skeleton) {
      return MakeError(ErrorCode::kCorrupt, "'" + path + "' lacks the mogra header attributes");
    }
    info.header = {frame_time->value(), unit_scale->value(), sha->value(), skeleton->value()};
    const Imath::Box2i window = header.dataWindow();
    info.frames = static_cast<uint32_t>(window.max.y - window.min.y + 1);
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
      info.channel_names.emplace_back(it.name());
    }
    return info;
  } catch (const std::exception& e) {
    return ExrError("cannot read '" + path + "'", e);
  }
}

Status ReadTakeExrFrames(const std::string& path, const Skeleton& skeleton, uint32_t first,
                         uint32_t end, std::vector<float>& out) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    const uint32_t frames = static_cast<uint32_t>(window.max.y - window.min.y + 1);
    if (first >= end || end > frames) {
      return MakeError(ErrorCode::kInvalidInput,
                       "frame range [" + std::to_string(first) + ", " + std::to_string(end) +
                           ") is outside the take's " + std::to_string(frames) + " frames");
    }
    for (uint32_t c = 0; c < skeleton.channel_count(); ++c) {
      if (!file.header().channels().findChannel(skeleton.ChannelName(c))) {
        return MakeError(ErrorCode::kCorrupt,
                         "'" + path + "' has no channel '" + skeleton.ChannelName(c) + "'");
      }
    }
    const size_t stride = sizeof(float) * skeleton.channel_count();
    out.resize(static_cast<size_t>(end - first) * skeleton.channel_count());
    char* base = reinterpret_cast<char*>(out.data()) -
                 (window.min.y + static_cast<ptrdiff_t>(first)) * stride;
    file.setFrameBuffer(MakeFrameBuffer(skeleton, base));
    file.readPixels(window.min.y + static_cast<int>(first),
                    window.min.y + static_cast<int>(end) - 1);
    return Status::Ok();
  } catch (const std::exception& e) {
    return ExrError("cannot read '" + path + "'", e);
  }
}

}  // namespace mogra
