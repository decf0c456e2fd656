#include "db/take_exr_core.h"

#include <cstring>

#include "db/take_exr_attributes.h"

namespace mogra {
namespace {

int64_t WriteAtOffset(exr_const_context_t, void* user, const void* buffer, uint64_t size,
                      uint64_t offset, exr_stream_error_func_ptr_t) {
  std::string& out = *static_cast<std::string*>(user);
  if (offset + size > out.size()) out.resize(offset + size);
  std::memcpy(out.data() + offset, buffer, size);
  return static_cast<int64_t>(size);
}

// OpenEXR's default handler prints to stderr; a library reports through its Status instead.
// The handler runs with the context locked (exr_get_user_data would deadlock), and a file is
// written or read on one thread, so the message goes to a thread-local slot.
thread_local std::string last_exr_error;

void KeepLastError(exr_const_context_t, exr_result_t, const char* message) {
  last_exr_error = message ? message : "";
}

Status CheckResult(exr_result_t result, const std::string& what) {
  if (result == EXR_ERR_SUCCESS) return Status::Ok();
  std::string message = what + ": " + exr_get_error_code_as_string(result);
  if (!last_exr_error.empty()) message += " (" + last_exr_error + ")";
  return MakeError(result == EXR_ERR_FILE_ACCESS ? ErrorCode::kIo : ErrorCode::kCorrupt, message);
}

}  // namespace

ExrCoreWriter::ExrCoreWriter(std::string& out) : out_(&out) {
  last_exr_error.clear();
}

ExrCoreWriter::~ExrCoreWriter() {
  if (context_) exr_finish(&context_);
}

Status ExrCoreWriter::Start() {
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.user_data = out_;
  init.write_fn = &WriteAtOffset;
  init.error_handler_fn = &KeepLastError;
  return Check(exr_start_write(&context_, "take.exr", EXR_WRITE_FILE_DIRECTLY, &init),
               "start the file");
}

Status ExrCoreWriter::Check(exr_result_t result, const char* what) const {
  if (result == EXR_ERR_SUCCESS) return Status::Ok();
  Status status = CheckResult(result, std::string("cannot encode the take as OpenEXR: ") + what);
  return MakeError(ErrorCode::kIo, status.error().message);
}

Status ExrCoreWriter::Finish() {
  const exr_result_t result = exr_finish(&context_);
  context_ = nullptr;
  return Check(result, "finish the file");
}

ExrCoreReader::~ExrCoreReader() {
  if (context_) exr_finish(&context_);
}

Status ExrCoreReader::Open(const std::string& path) {
  path_ = path;
  last_exr_error.clear();
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = &KeepLastError;
  return Check(exr_start_read(&context_, path.c_str(), &init), "open");
}

Status ExrCoreReader::Check(exr_result_t result, const char* what) const {
  return CheckResult(result, "cannot read '" + path_ + "': " + what);
}

Status WriteTakeAttributes(ExrCoreWriter& writer, int part, const TakeFileHeader& header) {
  exr_context_t context = writer.context();
  const exr_result_t results[] = {
      exr_attr_set_double(context, part, kTakeFrameTimeAttribute, header.frame_time),
      exr_attr_set_double(context, part, kTakeUnitScaleAttribute, header.unit_scale),
      exr_attr_set_string(context, part, kTakeSourceShaAttribute, header.source_sha256.c_str()),
      exr_attr_set_string(context, part, kTakeSkeletonAttribute, header.skeleton_json.c_str()),
  };
  for (exr_result_t result : results) {
    if (Status s = writer.Check(result, "set the mogra attributes"); !s) return s;
  }
  return Status::Ok();
}

Status ReadTakeAttributes(const ExrCoreReader& reader, TakeFileInfo& info) {
  exr_const_context_t context = reader.context();
  const char* sha = nullptr;
  const char* skeleton = nullptr;
  int32_t sha_length = 0, skeleton_length = 0;
  if (exr_attr_get_double(context, 0, kTakeFrameTimeAttribute, &info.header.frame_time) ||
      exr_attr_get_double(context, 0, kTakeUnitScaleAttribute, &info.header.unit_scale) ||
      exr_attr_get_string(context, 0, kTakeSourceShaAttribute, &sha_length, &sha) ||
      exr_attr_get_string(context, 0, kTakeSkeletonAttribute, &skeleton_length, &skeleton) ||
      sha_length < 0 || skeleton_length < 0) {
    return MakeError(ErrorCode::kCorrupt,
                     "'" + reader.path() + "' lacks the mogra header attributes");
  }
  info.header.source_sha256.assign(sha, static_cast<size_t>(sha_length));
  info.header.skeleton_json.assign(skeleton, static_cast<size_t>(skeleton_length));
  int32_t layout = 0;
  const exr_result_t has_layout = exr_attr_get_int(context, 0, kTakeLayoutAttribute, &layout);
  if (has_layout == EXR_ERR_NO_ATTR_BY_NAME) {
    info.layout = TakeLayout::kFrameScanlines;
  } else if (has_layout != EXR_ERR_SUCCESS || layout != 2) {
    return MakeError(ErrorCode::kUnsupported, "'" + reader.path() + "' has take layout " +
                                                  std::to_string(layout) +
                                                  ", which this mogra does not read (1 or 2)");
  } else {
    info.layout = TakeLayout::kChannelChunks;
  }
  info.precision = 0.0;
  if (exr_attr_get_double(context, 0, kTakePrecisionAttribute, &info.precision) !=
          EXR_ERR_SUCCESS ||
      !(info.precision >= 0.0)) {
    info.precision = 0.0;
  }
  return Status::Ok();
}

}  // namespace mogra
