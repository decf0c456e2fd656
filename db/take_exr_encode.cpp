// Layout 1 (frame scanlines): the take's motion as a ZIP-compressed OpenEXR scanline file, in
// memory. Imports write layout 2 (db/take_exr_chunked.cpp); this stays for comparison (the
// benches, the migration tests) and as the documented format of older databases.
//
// Why not Imf::OutputFile: OpenEXR 3.1 (Debian 12) compresses ZIP chunks with zlib, and at
// level 1 that was two thirds of an import's CPU time (docs/benchmarks.md). OpenEXR 3.2 moved
// to libdeflate for this reason. Here the OpenEXR Core API writes the file (header, chunk
// offset table, layout) and each chunk's payload is built by hand from the published ZIP chunk
// format: the scanlines' bytes in channel order, split into even and odd bytes, delta-coded
// (+128), then one zlib stream, which libdeflate writes byte-compatible with zlib's. Any
// OpenEXR reader decodes it (the tests read it back through Imf::InputFile). A chunk that
// would not shrink is stored raw, which readers recognise by its size, as OpenEXR itself does.
#include "db/take_exr_attributes.h"
#include "db/take_exr_core.h"
#include "db/take_store.h"

#include <OpenEXR/openexr.h>
#include <libdeflate.h>

#include <cstring>
#include <memory>
#include <string_view>
#include <unordered_map>

namespace mogra {
namespace {

constexpr uint32_t kLinesPerZipChunk = 16;  // EXR_COMPRESSION_ZIP; ZIPS would be 1

struct DeflateDeleter {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

// Builds chunk payloads; owns its scratch buffers so that a take's chunks allocate nothing.
class ZipChunkBuilder {
 public:
  ZipChunkBuilder(int level, size_t line_bytes)
      : compressor_(libdeflate_alloc_compressor(level)),
        packed_(line_bytes * kLinesPerZipChunk),
        predicted_(packed_.size()) {
    if (compressor_) {
      deflated_.resize(libdeflate_zlib_compress_bound(compressor_.get(), packed_.size()));
    }
  }
  bool valid() const { return compressor_ != nullptr; }

  // Lines [first, first + count) of `values` (frames × columns, row-major); `file_order[i]` is
  // the column of the file's i-th channel. The view stays valid until the next call.
  std::string_view Build(const float* values, size_t columns,
                         const std::vector<uint32_t>& file_order, uint32_t first, uint32_t count) {
    const size_t bytes = count * file_order.size() * sizeof(float);
    auto* packed = reinterpret_cast<float*>(packed_.data());
    for (uint32_t line = 0; line < count; ++line) {
      const float* row = values + (first + line) * columns;
      float* dst = packed + line * file_order.size();
      for (size_t i = 0; i < file_order.size(); ++i) dst[i] = row[file_order[i]];
    }
    SplitAndPredict(bytes);
    const size_t deflated = libdeflate_zlib_compress(compressor_.get(), predicted_.data(), bytes,
                                                     deflated_.data(), deflated_.size());
    if (deflated == 0 || deflated >= bytes) {
      return {reinterpret_cast<const char*>(packed_.data()), bytes};
    }
    return {reinterpret_cast<const char*>(deflated_.data()), deflated};
  }

 private:
  // The ZIP predictor: even bytes then odd bytes (floats' high bytes group together), then each
  // byte as the difference from its predecessor plus 128, modulo 256.
  void SplitAndPredict(size_t bytes) {
    const uint8_t* in = packed_.data();
    uint8_t* even = predicted_.data();
    uint8_t* odd = predicted_.data() + (bytes + 1) / 2;
    for (size_t i = 0; i + 1 < bytes; i += 2) {
      *even++ = in[i];
      *odd++ = in[i + 1];
    }
    if (bytes % 2) *even = in[bytes - 1];
    uint8_t previous = predicted_[0];
    for (size_t i = 1; i < bytes; ++i) {
      const uint8_t current = predicted_[i];
      predicted_[i] = static_cast<uint8_t>(current - previous + 128);
      previous = current;
    }
  }

  std::unique_ptr<libdeflate_compressor, DeflateDeleter> compressor_;
  std::vector<uint8_t> packed_;
  std::vector<uint8_t> predicted_;
  std::vector<uint8_t> deflated_;
};

Status WriteHeader(ExrCoreWriter& writer, int& part, const Skeleton& skeleton, const Motion& motion,
                   const TakeFileHeader& info) {
  exr_context_t context = writer.context();
  const int height = static_cast<int>(motion.frame_count());
  if (Status s = writer.Check(exr_add_part(context, nullptr, EXR_STORAGE_SCANLINE, &part),
                              "add the image part");
      !s) {
    return s;
  }
  // One pixel wide, one scanline per frame.
  if (Status s = writer.Check(
          exr_initialize_required_attr_simple(context, part, 1, height, EXR_COMPRESSION_ZIP),
          "set the required attributes");
      !s) {
    return s;
  }
  // Like Imf, flag long names (32-255 bytes) only when a channel needs them: the file then
  // stays readable by pre-2.0 readers whenever it can.
  bool long_names = false;
  for (uint32_t c = 0; c < skeleton.channel_count(); ++c) {
    long_names = long_names || skeleton.ChannelName(c).size() > 31;
  }
  if (Status s = writer.Check(exr_set_longname_support(context, long_names ? 1 : 0),
                              "enable long channel names");
      !s) {
    return s;
  }
  for (uint32_t c = 0; c < skeleton.channel_count(); ++c) {
    const std::string name = skeleton.ChannelName(c);
    if (Status s = writer.Check(exr_add_channel(context, part, name.c_str(), EXR_PIXEL_FLOAT,
                                                EXR_PERCEPTUALLY_LINEAR, 1, 1),
                                "add a channel");
        !s) {
      return s;
    }
  }
  if (Status s = WriteTakeAttributes(writer, part, info); !s) return s;
  return writer.Check(exr_write_header(context), "write the header");
}

// The column of each channel in the file's order (OpenEXR sorts channels by name).
Result<std::vector<uint32_t>> FileChannelOrder(ExrCoreWriter& writer, int part,
                                               const Skeleton& skeleton) {
  const exr_attr_chlist_t* channels = nullptr;
  if (Status s =
          writer.Check(exr_get_channels(writer.context(), part, &channels), "list the channels");
      !s) {
    return s.error();
  }
  std::unordered_map<std::string, uint32_t> column_of;
  for (uint32_t c = 0; c < skeleton.channel_count(); ++c) column_of[skeleton.ChannelName(c)] = c;
  std::vector<uint32_t> order;
  for (int i = 0; i < channels->num_channels; ++i) {
    auto it = column_of.find(channels->entries[i].name.str);
    if (it == column_of.end()) return MakeError(ErrorCode::kInternal, "EXR channel list mismatch");
    order.push_back(it->second);
  }
  if (order.size() != skeleton.channel_count()) {
    return MakeError(ErrorCode::kInternal, "EXR channel list mismatch");
  }
  return order;
}

Status WriteChunks(ExrCoreWriter& writer, int part, const Motion& motion,
                   const std::vector<uint32_t>& file_order, int zip_level) {
  ZipChunkBuilder builder(zip_level, file_order.size() * sizeof(float));
  if (!builder.valid()) {
    return MakeError(ErrorCode::kInvalidInput,
                     "ZIP level " + std::to_string(zip_level) + " is outside 0-12");
  }
  const uint32_t frames = motion.frame_count();
  for (uint32_t first = 0; first < frames; first += kLinesPerZipChunk) {
    const uint32_t count = std::min(kLinesPerZipChunk, frames - first);
    const std::string_view payload =
        builder.Build(motion.values().data(), motion.channel_count(), file_order, first, count);
    if (Status s =
            writer.Check(exr_write_scanline_chunk(writer.context(), part, static_cast<int>(first),
                                                  payload.data(), payload.size()),
                         "write a chunk");
        !s) {
      return s;
    }
  }
  return Status::Ok();
}

}  // namespace

Result<std::string> EncodeFrameScanlinesExr(const Skeleton& skeleton, const Motion& motion,
                                            const TakeFileHeader& header, int zip_level) {
  std::string encoded;
  // Float data barely compresses in this layout: the raw size plus the header is a tight bound.
  encoded.reserve(motion.values().size_bytes() + header.skeleton_json.size() + size_t{64} * 1024);
  ExrCoreWriter writer(encoded);
  int part = 0;
  if (Status s = writer.Start(); !s) return s.error();
  if (Status s = WriteHeader(writer, part, skeleton, motion, header); !s) return s.error();
  auto order = FileChannelOrder(writer, part, skeleton);
  if (!order) return order.error();
  if (Status s = WriteChunks(writer, part, motion, *order, zip_level); !s) return s.error();
  if (Status s = writer.Finish(); !s) return s.error();
  return encoded;
}

Result<std::string> EncodeTakeExr(const Skeleton& skeleton, const Motion& motion,
                                  const TakeFileHeader& header, const TakeEncoding& encoding) {
  if (motion.channel_count() != skeleton.channel_count() || motion.frame_count() == 0) {
    return MakeError(ErrorCode::kInternal, "motion does not match its skeleton");
  }
  if (encoding.layout == TakeLayout::kChannelChunks) {
    return EncodeChannelChunksExr(skeleton, motion, header, encoding);
  }
  if (!encoding.steps.empty()) {
    return MakeError(ErrorCode::kInvalidInput, "the lossy mode needs layout 2 (channel chunks)");
  }
  return EncodeFrameScanlinesExr(skeleton, motion, header, encoding.level);
}

}  // namespace mogra
