#include "board/zip_archive.h"

#include <zip.h>

#include <memory>
#include <set>

namespace mogra {
namespace {

Error ZipError(const std::string& what, zip_error_t* error) {
  return MakeError(ErrorCode::kInternal, "zip: " + what + ": " + zip_error_strerror(error));
}

struct LocalError {  // zip_error_strerror allocates inside the error; fini frees it
  zip_error_t error;
  LocalError() { zip_error_init(&error); }
  ~LocalError() { zip_error_fini(&error); }
};

struct SourceFree {
  void operator()(zip_source_t* source) const { zip_source_free(source); }
};

}  // namespace

Result<std::string> ZipArchive(std::span<const ZipEntry> entries, std::time_t modified) {
  std::set<std::string_view> names;
  for (const ZipEntry& e : entries) {
    if (e.name.empty() || !names.insert(e.name).second) {
      return MakeError(ErrorCode::kInvalidInput,
                       "zip: empty or repeated entry name '" + e.name + "'");
    }
  }
  if (entries.empty()) {  // libzip writes nothing for an empty archive: its end record alone
    std::string end_record = "PK\x05\x06";
    end_record.append(18, '\0');
    return end_record;
  }
  LocalError local;
  // The archive is written into this buffer source; kept past zip_close to read it back.
  std::unique_ptr<zip_source_t, SourceFree> buffer(
      zip_source_buffer_create(nullptr, 0, 0, &local.error));
  if (!buffer) return ZipError("buffer", &local.error);
  zip_source_keep(buffer.get());
  zip_t* archive = zip_open_from_source(buffer.get(), ZIP_TRUNCATE, &local.error);
  if (!archive) {
    zip_source_free(buffer.get());  // the reference the archive would have taken
    return ZipError("open", &local.error);
  }
  for (const ZipEntry& e : entries) {
    zip_source_t* data = zip_source_buffer(archive, e.bytes.data(), e.bytes.size(), 0);
    const zip_int64_t index =
        data ? zip_file_add(archive, e.name.c_str(), data, ZIP_FL_ENC_UTF_8) : -1;
    if (index < 0) {
      if (data) zip_source_free(data);
      Error failed = ZipError("add " + e.name, zip_get_error(archive));
      zip_discard(archive);
      return failed;
    }
    zip_set_file_compression(archive, static_cast<zip_uint64_t>(index), ZIP_CM_DEFLATE, 6);
    zip_file_set_mtime(archive, static_cast<zip_uint64_t>(index), modified, 0);
  }
  if (zip_close(archive) != 0) {
    Error failed = ZipError("write", zip_get_error(archive));
    zip_discard(archive);
    return failed;
  }
  std::string out;
  if (zip_source_open(buffer.get()) != 0) return ZipError("read", zip_source_error(buffer.get()));
  zip_source_seek(buffer.get(), 0, SEEK_END);
  const zip_int64_t size = zip_source_tell(buffer.get());
  zip_source_seek(buffer.get(), 0, SEEK_SET);
  out.resize(size > 0 ? static_cast<size_t>(size) : 0);
  const zip_int64_t read = out.empty() ? 0 : zip_source_read(buffer.get(), out.data(), out.size());
  zip_source_close(buffer.get());
  if (read != static_cast<zip_int64_t>(out.size()))
    return MakeError(ErrorCode::kInternal, "zip: short read of the archive");
  return out;
}

}  // namespace mogra
