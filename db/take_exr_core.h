// The OpenEXR Core API plumbing both take layouts share (db/take_store.h): a writer into a
// string, a reader of a file, and mogra's header attributes. Errors come back as Status with
// OpenEXR's own message, never on stderr.
#pragma once

#include <OpenEXR/openexr.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"
#include "db/take_store.h"

namespace mogra {

// Writes one EXR file into `out` (grown as chunks arrive).
class ExrCoreWriter {
 public:
  explicit ExrCoreWriter(std::string& out);
  ~ExrCoreWriter();
  ExrCoreWriter(const ExrCoreWriter&) = delete;
  ExrCoreWriter& operator=(const ExrCoreWriter&) = delete;

  Status Start();
  Status Check(exr_result_t result, const char* what) const;
  // Flushes the chunk offset table; the file is complete only after this.
  Status Finish();
  exr_context_t context() const { return context_; }

 private:
  std::string* out_;
  exr_context_t context_ = nullptr;
};

// Reads one EXR file; only what is asked for is read (the header, then chunk by chunk).
class ExrCoreReader {
 public:
  ExrCoreReader() = default;
  ~ExrCoreReader();
  ExrCoreReader(const ExrCoreReader&) = delete;
  ExrCoreReader& operator=(const ExrCoreReader&) = delete;

  Status Open(const std::string& path);
  Status Check(exr_result_t result, const char* what) const;
  exr_const_context_t context() const { return context_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  exr_context_t context_ = nullptr;
};

// Sets mogra.frameTime, mogra.unitScale, mogra.sourceSha256, mogra.skeleton on part `part`.
Status WriteTakeAttributes(ExrCoreWriter& writer, int part, const TakeFileHeader& header);
// Reads them back (kCorrupt if one is missing), with the layout (mogra.layout, 1 when absent:
// files written before layout 2 have no such attribute) and mogra.precision (0 when absent).
Status ReadTakeAttributes(const ExrCoreReader& reader, TakeFileInfo& info);

// The two layouts' encoders (EncodeTakeExr dispatches; the motion matches the skeleton) and
// layout 2's reader (ReadTakeExrFrames dispatches; `info` from ReadTakeExrInfo of that file).
Result<std::string> EncodeFrameScanlinesExr(const Skeleton& skeleton, const Motion& motion,
                                            const TakeFileHeader& header, int zip_level);
Result<std::string> EncodeChannelChunksExr(const Skeleton& skeleton, const Motion& motion,
                                           const TakeFileHeader& header,
                                           const TakeEncoding& encoding);
// Completes `info` (frames, chunk frames, channel names) from layout 2's attributes.
Status ReadChannelChunksInfo(const ExrCoreReader& reader, TakeFileInfo& info);
Status ReadChannelChunks(const ExrCoreReader& reader, const TakeFileInfo& info,
                         const Skeleton& skeleton, uint32_t first, uint32_t end,
                         std::vector<float>& out, std::string_view content_key = {});

}  // namespace mogra
