#include "db/take_store.h"

#include "db/skeleton_json.h"
#include "db/take_exr_core.h"

#include <OpenEXR/openexr.h>

#include <algorithm>
#include <cstring>

namespace mogra {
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

// Layout 1 through OpenEXR's Core decoder (any ZIP-compressed scanline file OpenEXR writes): one
// pixel per scanline, a scanline per frame, a channel per column. Not through Imf::InputFile:
// OpenEXR 3.1's Imf crashed on damaged headers that Core reads as errors (mogra_fuzz_take_file:
// a bad delete[] in ~OpaqueAttribute inside InputFile's constructor).
Status ReadFrameScanlines(const ExrCoreReader& reader, const Skeleton& skeleton, uint32_t first,
                          uint32_t end, std::vector<float>& out) {
  exr_const_context_t context = reader.context();
  exr_attr_box2i_t window{};
  MOGRA_TRY(reader.Check(exr_get_data_window(context, 0, &window), "read the data window"));
  if (window.max.x != window.min.x) {
    return MakeError(ErrorCode::kCorrupt,
                     "'" + reader.path() + "' is not one pixel wide: not a take file");
  }
  const size_t columns = skeleton.channel_count();
  const size_t row_bytes = sizeof(float) * columns;
  int32_t lines_per_chunk = 0;
  MOGRA_TRY(reader.Check(exr_get_scanlines_per_chunk(context, 0, &lines_per_chunk),
                         "read the lines per chunk"));
  if (lines_per_chunk <= 0 || lines_per_chunk > 256) {
    return MakeError(ErrorCode::kCorrupt, "'" + reader.path() +
                                              "': " + std::to_string(lines_per_chunk) +
                                              " lines per chunk: not a ZIP scanline take file");
  }
  out.resize(static_cast<size_t>(end - first) * columns);
  std::vector<float> lines(static_cast<size_t>(lines_per_chunk) * columns);
  // The skeleton's column of each of the file's channels (-1: not the skeleton's), found once:
  // every chunk lists the channels in the file's order.
  std::vector<int32_t> column_of;
  const int64_t wanted_first = int64_t{window.min.y} + first;
  const int64_t wanted_end = int64_t{window.min.y} + end;
  for (int64_t y = wanted_first; y < wanted_end;) {
    exr_chunk_info_t chunk{};
    MOGRA_TRY(reader.Check(exr_read_scanline_chunk_info(context, 0, static_cast<int>(y), &chunk),
                           "read a chunk's table entry"));
    if (chunk.height <= 0 || chunk.height > lines_per_chunk || chunk.start_y > y ||
        int64_t{chunk.start_y} + chunk.height <= y) {
      return MakeError(ErrorCode::kCorrupt, "'" + reader.path() + "': the chunk of line " +
                                                std::to_string(y) + " does not hold it");
    }
    exr_decode_pipeline_t decoder{};  // EXR_DECODE_PIPELINE_INITIALIZER, without clang's warning
    MOGRA_TRY(reader.Check(exr_decoding_initialize(context, 0, &chunk, &decoder),
                           "start decoding a chunk"));
    if (column_of.empty()) {
      column_of.assign(static_cast<size_t>(decoder.channel_count), -1);
      for (int16_t i = 0; i < decoder.channel_count; ++i) {
        for (size_t c = 0; c < columns; ++c) {
          if (skeleton.ChannelName(static_cast<uint32_t>(c)) == decoder.channels[i].channel_name) {
            column_of[static_cast<size_t>(i)] = static_cast<int32_t>(c);
            break;
          }
        }
      }
    }
    size_t found = 0;
    for (int16_t i = 0; i < decoder.channel_count && static_cast<size_t>(i) < column_of.size();
         ++i) {
      exr_coding_channel_info_t& channel = decoder.channels[i];
      const int32_t c = column_of[static_cast<size_t>(i)];
      channel.decode_to_ptr = nullptr;  // a channel the skeleton does not name is skipped
      if (c < 0) continue;
      channel.decode_to_ptr = reinterpret_cast<uint8_t*>(lines.data() + c);
      channel.user_bytes_per_element = sizeof(float);
      channel.user_data_type = EXR_PIXEL_FLOAT;
      channel.user_pixel_stride = static_cast<int32_t>(row_bytes);
      channel.user_line_stride = static_cast<int32_t>(row_bytes);
      ++found;
    }
    Status decoded =
        found == columns
            ? reader.Check(exr_decoding_choose_default_routines(context, 0, &decoder),
                           "choose how to decode a chunk")
            : Status(MakeError(ErrorCode::kCorrupt,
                               "'" + reader.path() + "' lacks a channel of the take's skeleton"));
    if (decoded) decoded = reader.Check(exr_decoding_run(context, 0, &decoder), "decode a chunk");
    exr_decoding_destroy(context, &decoder);
    MOGRA_TRY(decoded);
    const int64_t from = std::max<int64_t>(y, chunk.start_y);
    const int64_t to = std::min<int64_t>(wanted_end, int64_t{chunk.start_y} + chunk.height);
    std::memcpy(out.data() + static_cast<size_t>(from - wanted_first) * columns,
                lines.data() + static_cast<size_t>(from - chunk.start_y) * columns,
                static_cast<size_t>(to - from) * row_bytes);
    y = to;
  }
  return Status::Ok();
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
  return ReadFrameScanlines(reader, skeleton, first, end, out);
}

}  // namespace mogra
