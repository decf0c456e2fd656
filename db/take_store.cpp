#include "db/take_store.h"

#include "db/take_exr_attributes.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <algorithm>
#include <cstring>
#include <exception>

namespace mogra {
namespace {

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

Result<TakeFileInfo> ReadTakeExrInfo(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    TakeFileInfo info;
    const auto* frame_time =
        header.findTypedAttribute<Imf::DoubleAttribute>(kTakeFrameTimeAttribute);
    const auto* unit_scale =
        header.findTypedAttribute<Imf::DoubleAttribute>(kTakeUnitScaleAttribute);
    const auto* sha = header.findTypedAttribute<Imf::StringAttribute>(kTakeSourceShaAttribute);
    const auto* skeleton = header.findTypedAttribute<Imf::StringAttribute>(kTakeSkeletonAttribute);
    if (!frame_time || !unit_scale || !sha || !skeleton) {
      return MakeError(ErrorCode::kCorrupt, "'" + path + "' lacks the mogra header attributes");
    }
    info.header = {frame_time->value(), unit_scale->value(), sha->value(), skeleton->value()};
    const Imath::Box2i& window = header.dataWindow();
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
