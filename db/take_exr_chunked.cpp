// Layout 2 (channel chunks) of the take store, db/take_store.h: the container. The chunks'
// bytes are db/take_chunk_codec.h's; this file puts them in an OpenEXR deep scanline image (one
// pixel wide, one scanline per chunk, UINT samples, no EXR compression), so the file stays an
// ordinary EXR (exrheader and Imf::DeepScanLineInputFile open it, the header is inspectable)
// and its chunk offset table gives each chunk's place: reading frames [a, b) reads the header,
// the offset table and the chunks covering [a, b), nothing else.
#include <OpenEXR/openexr.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <string>
#include <string_view>

#include "db/take_chunk_codec.h"
#include "db/take_exr_attributes.h"
#include "db/take_exr_core.h"
#include "db/take_store.h"

namespace mogra {
namespace {

std::vector<ChannelCoding> CodingFor(const Skeleton& skeleton, double unit_scale,
                                     const std::vector<double>& steps) {
  std::vector<ChannelCoding> coding(skeleton.channel_count());
  for (uint32_t c = 0; c < skeleton.channel_count(); ++c) {
    coding[c].scale = IsPosition(skeleton.ChannelTypeAt(c)) ? unit_scale : 1.0;
    if (!steps.empty()) coding[c].step = steps[c];
  }
  return coding;
}

// FNV-1a (32 bits) of the column names, '\n'-separated: a reader given another skeleton than the
// writer's (other names, or the same ones in another order) fails instead of misreading columns.
int32_t ChannelsHash(const Skeleton& skeleton) {
  uint32_t hash = 2166136261u;
  auto add = [&hash](char ch) { hash = (hash ^ static_cast<uint8_t>(ch)) * 16777619u; };
  // The bytes of Skeleton::ChannelName ("Hips.Xrotation"), without building the strings: every
  // read computes this.
  for (uint32_t c = 0; c < skeleton.channel_count(); ++c) {
    if (c) add('\n');
    for (char ch : skeleton.name(skeleton.ChannelJoint(c))) add(ch);
    add('.');
    for (char ch : ChannelTypeName(skeleton.ChannelTypeAt(c))) add(ch);
  }
  return static_cast<int32_t>(hash);
}

// What a reader accepts as a chunk's length (a corrupt header cannot ask for more).
constexpr int32_t kMaxChunkFrames = 1 << 16;

uint32_t ChunkCount(uint32_t frames, uint32_t chunk_frames) {
  return (frames + chunk_frames - 1) / chunk_frames;
}

Status WriteHeader(ExrCoreWriter& writer, int& part, const Skeleton& skeleton, uint32_t frames,
                   const TakeFileHeader& header, const TakeEncoding& encoding) {
  exr_context_t context = writer.context();
  MOGRA_TRY(writer.Check(exr_add_part(context, nullptr, EXR_STORAGE_DEEP_SCANLINE, &part),
                         "add the image part"));
  const int chunks = static_cast<int>(ChunkCount(frames, kChunkFrames));
  MOGRA_TRY(writer.Check(
      exr_initialize_required_attr_simple(context, part, 1, chunks, EXR_COMPRESSION_NONE),
      "set the required attributes"));
  MOGRA_TRY(writer.Check(exr_add_channel(context, part, kTakeChunkChannel, EXR_PIXEL_UINT,
                                         EXR_PERCEPTUALLY_LINEAR, 1, 1),
                         "add the chunk channel"));
  MOGRA_TRY(WriteTakeAttributes(writer, part, header));
  const exr_result_t results[] = {
      exr_attr_set_int(context, part, kTakeLayoutAttribute,
                       static_cast<int32_t>(TakeLayout::kChannelChunks)),
      exr_attr_set_int(context, part, kTakeFramesAttribute, static_cast<int32_t>(frames)),
      exr_attr_set_int(context, part, kTakeChunkFramesAttribute,
                       static_cast<int32_t>(kChunkFrames)),
      exr_attr_set_int(context, part, kTakeChannelCountAttribute,
                       static_cast<int32_t>(skeleton.channel_count())),
      exr_attr_set_int(context, part, kTakeChannelsHashAttribute, ChannelsHash(skeleton)),
      encoding.steps.empty()
          ? EXR_ERR_SUCCESS
          : exr_attr_set_double(context, part, kTakePrecisionAttribute, encoding.precision),
  };
  for (exr_result_t result : results) {
    MOGRA_TRY(writer.Check(result, "set the layout attributes"));
  }
  return writer.Check(exr_write_header(context), "write the header");
}

}  // namespace

Result<std::string> EncodeChannelChunksExr(const Skeleton& skeleton, const Motion& motion,
                                           const TakeFileHeader& header,
                                           const TakeEncoding& encoding) {
  if (!encoding.steps.empty() && encoding.steps.size() != skeleton.channel_count()) {
    return MakeError(ErrorCode::kInternal, "one quantization step per channel expected");
  }
  ChunkCoder coder(encoding.level);
  if (!coder.valid()) {
    return MakeError(ErrorCode::kInvalidInput,
                     "deflate level " + std::to_string(encoding.level) + " is outside 0-12");
  }
  const uint32_t frames = motion.frame_count();
  const size_t columns = skeleton.channel_count();
  if (frames > static_cast<uint32_t>(INT32_MAX)) {
    return MakeError(ErrorCode::kInvalidInput, "take too long for one file");
  }
  const std::vector<ChannelCoding> coding = CodingFor(skeleton, header.unit_scale, encoding.steps);
  std::string encoded;
  encoded.reserve(motion.values().size_bytes() / 4 + header.skeleton_json.size() +
                  size_t{64} * 1024);
  ExrCoreWriter writer(encoded);
  int part = 0;
  MOGRA_TRY(writer.Start());
  MOGRA_TRY(WriteHeader(writer, part, skeleton, frames, header, encoding));
  std::string chunk;
  std::vector<uint8_t> samples;
  for (uint32_t first = 0, y = 0; first < frames; first += kChunkFrames, ++y) {
    const uint32_t count = std::min(kChunkFrames, frames - first);
    MOGRA_TRY(coder.Encode(motion.values().data() + size_t{first} * columns, columns, columns,
                           count, coding.data(), chunk));
    // The samples: a u32 byte count, the bytes, zero padding to a whole u32.
    const size_t words = 1 + (chunk.size() + 3) / 4;
    samples.assign(words * 4, 0);
    const uint32_t bytes = static_cast<uint32_t>(chunk.size());
    std::memcpy(samples.data(), &bytes, 4);
    std::memcpy(samples.data() + 4, chunk.data(), chunk.size());
    const int32_t sample_count = static_cast<int32_t>(words);
    MOGRA_TRY(writer.Check(exr_write_deep_scanline_chunk(
                               writer.context(), part, static_cast<int>(y), samples.data(),
                               samples.size(), samples.size(), &sample_count, sizeof sample_count),
                           "write a chunk"));
  }
  MOGRA_TRY(writer.Finish());
  return encoded;
}

Status ReadChannelChunksInfo(const ExrCoreReader& reader, TakeFileInfo& info) {
  exr_const_context_t context = reader.context();
  exr_storage_t storage = EXR_STORAGE_LAST_TYPE;
  int32_t frames = 0, chunk_frames = 0, channels = 0, hash = 0;
  if (exr_get_storage(context, 0, &storage) || storage != EXR_STORAGE_DEEP_SCANLINE ||
      exr_attr_get_int(context, 0, kTakeFramesAttribute, &frames) ||
      exr_attr_get_int(context, 0, kTakeChunkFramesAttribute, &chunk_frames) ||
      exr_attr_get_int(context, 0, kTakeChannelCountAttribute, &channels) ||
      exr_attr_get_int(context, 0, kTakeChannelsHashAttribute, &hash) || frames <= 0 ||
      chunk_frames <= 0 || channels <= 0) {
    return MakeError(ErrorCode::kCorrupt,
                     "'" + reader.path() +
                         "' lacks the layout 2 attributes (mogra.frames, "
                         "mogra.chunkFrames, mogra.channelCount, mogra.channelsHash on a deep "
                         "scanline image)");
  }
  if (chunk_frames > kMaxChunkFrames) {
    return MakeError(ErrorCode::kCorrupt, "'" + reader.path() + "' has chunks of " +
                                              std::to_string(chunk_frames) + " frames (at most " +
                                              std::to_string(kMaxChunkFrames) + ")");
  }
  int32_t chunks = 0;
  MOGRA_TRY(reader.Check(exr_get_chunk_count(context, 0, &chunks), "count the chunks"));
  if (static_cast<int64_t>(chunks) !=
      static_cast<int64_t>(
          ChunkCount(static_cast<uint32_t>(frames), static_cast<uint32_t>(chunk_frames)))) {
    return MakeError(ErrorCode::kCorrupt, "'" + reader.path() + "' has " + std::to_string(chunks) +
                                              " chunks for " + std::to_string(frames) + " frames");
  }
  info.frames = static_cast<uint32_t>(frames);
  info.chunk_frames = static_cast<uint32_t>(chunk_frames);
  info.channel_count = static_cast<uint32_t>(channels);
  info.channels_hash = hash;
  return Status::Ok();
}

namespace {

// The last few chunks decoded under a content key (ReadTakeExrFrames), per thread. A short clip
// inflates a whole chunk; the clips of one take that follow it often lie in the same chunk.
class DecodedChunkCache {
 public:
  struct Entry {
    std::string key;
    uint32_t first_frame = 0;  // of the chunk: whatever the chunk size, the rows are these frames
    uint32_t rows = 0;         // decoded rows: a prefix of the chunk
    size_t columns = 0;
    uint64_t used = 0;
    std::vector<float> values;
  };
  // Chunks larger than this are decoded but not kept (bounds the cache at 8 MB per thread).
  static constexpr size_t kMaxValues = size_t{1} << 18;

  const Entry* Find(std::string_view key, uint32_t first_frame, size_t columns, uint32_t rows) {
    for (Entry& e : entries_) {
      if (e.rows >= rows && e.first_frame == first_frame && e.columns == columns && e.key == key) {
        e.used = ++clock_;
        return &e;
      }
    }
    return nullptr;
  }
  // The least recently used entry, emptied and labelled for `key`/`first_frame`; its values are
  // the caller's to fill (rows × columns), and count only once the caller sets `rows`.
  Entry& Claim(std::string_view key, uint32_t first_frame, size_t columns) {
    Entry* oldest = &entries_[0];
    for (Entry& e : entries_) oldest = e.used < oldest->used ? &e : oldest;
    oldest->key.assign(key);
    oldest->first_frame = first_frame;
    oldest->columns = columns;
    oldest->rows = 0;
    oldest->used = ++clock_;
    return *oldest;
  }

 private:
  std::array<Entry, 8> entries_;
  uint64_t clock_ = 0;
};

// Per thread, like the coder and its buffers.
thread_local DecodedChunkCache decoded_chunks;

}  // namespace

void ForgetDecodedChunks() {
  decoded_chunks = DecodedChunkCache();
}

Status ReadChannelChunks(const ExrCoreReader& reader, const TakeFileInfo& info,
                         const Skeleton& skeleton, uint32_t first, uint32_t end,
                         std::vector<float>& out, std::string_view content_key) {
  const size_t columns = skeleton.channel_count();
  if (info.channel_count != columns || info.channels_hash != ChannelsHash(skeleton)) {
    return MakeError(ErrorCode::kCorrupt,
                     "'" + reader.path() + "' holds " + std::to_string(info.channel_count) +
                         " channels that are not its skeleton's " + std::to_string(columns) +
                         " (other names or another order)");
  }
  const std::vector<ChannelCoding> coding = CodingFor(skeleton, info.header.unit_scale, {});
  thread_local ChunkCoder coder;
  thread_local std::vector<uint8_t> packed;
  thread_local std::vector<float> scratch;
  DecodedChunkCache& cache = decoded_chunks;
  out.resize(size_t{end - first} * columns);
  const uint32_t chunk_frames = info.chunk_frames;
  if (size_t{chunk_frames} * columns > kMaxChunkValues) {
    return MakeError(ErrorCode::kCorrupt, "'" + reader.path() + "' has chunks too large to read");
  }
  // The largest chunk the encoder can write: the raw chunk (headers and residual planes), plus
  // what deflate adds to data that does not shrink, plus the byte count and padding.
  const uint64_t raw_limit = columns * 13 + 4 * columns * uint64_t{chunk_frames};
  const uint64_t packed_limit = 8 + raw_limit + raw_limit / 64 + 4096;
  exr_const_context_t context = reader.context();
  for (uint32_t y = first / chunk_frames; y * chunk_frames < end; ++y) {
    const uint32_t chunk_first = y * chunk_frames;
    const uint32_t count = std::min(chunk_frames, info.frames - chunk_first);
    // Frames after the range's end in this chunk are not reconstructed.
    const uint32_t prefix = std::min(end, chunk_first + count) - chunk_first;
    const uint32_t from = std::max(first, chunk_first);
    const uint32_t to = chunk_first + prefix;
    auto copy_out = [&](const float* decoded) {
      std::memcpy(out.data() + size_t{from - first} * columns,
                  decoded + size_t{from - chunk_first} * columns,
                  size_t{to - from} * columns * sizeof(float));
    };
    const bool cacheable =
        !content_key.empty() && size_t{count} * columns <= DecodedChunkCache::kMaxValues;
    if (cacheable) {
      if (const auto* hit = cache.Find(content_key, chunk_first, columns, prefix)) {
        copy_out(hit->values.data());
        continue;
      }
    }
    exr_chunk_info_t chunk{};
    MOGRA_TRY(reader.Check(exr_read_scanline_chunk_info(context, 0, static_cast<int>(y), &chunk),
                           "locate a chunk"));
    if (chunk.packed_size < 4 || chunk.packed_size > packed_limit ||
        chunk.sample_count_table_size != sizeof(int32_t)) {
      return MakeError(ErrorCode::kCorrupt,
                       "'" + reader.path() + "' chunk " + std::to_string(y) + " has a bad size");
    }
    packed.resize(chunk.packed_size);
    int32_t sample_count = 0;
    MOGRA_TRY(reader.Check(exr_read_deep_chunk(context, 0, &chunk, packed.data(), &sample_count),
                           "read a chunk"));
    uint32_t bytes = 0;
    std::memcpy(&bytes, packed.data(), 4);
    if (bytes > chunk.packed_size - 4) {
      return MakeError(ErrorCode::kCorrupt,
                       "'" + reader.path() + "' chunk " + std::to_string(y) + " is truncated");
    }
    DecodedChunkCache::Entry* entry =
        cacheable ? &cache.Claim(content_key, chunk_first, columns) : nullptr;
    std::vector<float>& decoded = entry ? entry->values : scratch;
    decoded.resize(size_t{prefix} * columns);
    if (Status s = coder.Decode(reinterpret_cast<const char*>(packed.data()) + 4, bytes, columns,
                                count, coding.data(), decoded.data(), columns, prefix);
        !s) {
      return MakeError(ErrorCode::kCorrupt, "'" + reader.path() + "' chunk " + std::to_string(y) +
                                                ": " + s.error().message);
    }
    if (entry) entry->rows = prefix;  // complete: only now can a later read use it
    copy_out(decoded.data());
  }
  return Status::Ok();
}

}  // namespace mogra
