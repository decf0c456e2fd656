#include "db/take_store.h"

#include "db/skeleton_json.h"
#include "db/take_exr_core.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>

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

namespace {

// Layout 1's channel list (the EXR's own channels, in its sorted order).
Status ReadFrameScanlinesInfo(const ExrCoreReader& reader, TakeFileInfo& info) {
  exr_const_context_t context = reader.context();
  exr_attr_box2i_t window{};
  const exr_attr_chlist_t* channels = nullptr;
  MOGRA_TRY(reader.Check(exr_get_data_window(context, 0, &window), "read the data window"));
  MOGRA_TRY(reader.Check(exr_get_channels(context, 0, &channels), "list the channels"));
  info.frames = static_cast<uint32_t>(static_cast<int64_t>(window.max.y) - window.min.y + 1);
  info.chunk_frames = 16;
  info.channel_names.clear();
  for (int i = 0; i < channels->num_channels; ++i) {
    info.channel_names.emplace_back(channels->entries[i].name.str,
                                    static_cast<size_t>(channels->entries[i].name.length));
  }
  return Status::Ok();
}

Result<TakeFileInfo> ReadInfo(const ExrCoreReader& reader) {
  TakeFileInfo info;
  MOGRA_TRY(ReadTakeAttributes(reader, info));
  if (info.layout == TakeLayout::kChannelChunks) {
    MOGRA_TRY(ReadChannelChunksInfo(reader, info));
  } else {
    MOGRA_TRY(ReadFrameScanlinesInfo(reader, info));
  }
  return info;
}

// Layout 1 through Imf (any ZIP-compressed scanline file OpenEXR writes).
Status ReadFrameScanlines(const std::string& path, const Skeleton& skeleton, uint32_t first,
                          uint32_t end, std::vector<float>& out) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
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

}  // namespace

Result<TakeFileInfo> ReadTakeExrInfo(const std::string& path) {
  ExrCoreReader reader;
  MOGRA_TRY(reader.Open(path));
  auto info = ReadInfo(reader);
  if (!info || info->layout != TakeLayout::kChannelChunks) return info;
  // Layout 2 names its channels through its skeleton (parsed here only: reads need no names).
  if (auto skeleton = SkeletonFromJson(info->header.skeleton_json); skeleton) {
    for (uint32_t c = 0; c < skeleton->channel_count(); ++c) {
      info->channel_names.push_back(skeleton->ChannelName(c));
    }
  }
  return info;
}

Status ReadTakeExrFrames(const std::string& path, const Skeleton& skeleton, uint32_t first,
                         uint32_t end, std::vector<float>& out, std::string_view content_key) {
  ExrCoreReader reader;
  MOGRA_TRY(reader.Open(path));
  auto info = ReadInfo(reader);
  if (!info) return info.error();
  if (first >= end || end > info->frames) {
    return MakeError(ErrorCode::kInvalidInput,
                     "frame range [" + std::to_string(first) + ", " + std::to_string(end) +
                         ") is outside the take's " + std::to_string(info->frames) + " frames");
  }
  if (info->layout == TakeLayout::kChannelChunks) {
    return ReadChannelChunks(reader, *info, skeleton, first, end, out, content_key);
  }
  return ReadFrameScanlines(path, skeleton, first, end, out);
}

}  // namespace mogra
