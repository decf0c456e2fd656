#include "core/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

namespace mogra {
namespace {

struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

std::string TempSuffix() {
  std::random_device device;
  std::uniform_int_distribution<unsigned> digit(0, 35);
  std::string suffix = ".tmp-";
  for (int i = 0; i < 10; ++i) {
    const unsigned d = digit(device);
    suffix += static_cast<char>(d < 10 ? '0' + d : 'a' + d - 10);
  }
  return suffix;
}

}  // namespace

std::string SystemErrorMessage(std::string_view what, const std::string& path) {
  return std::string(what) + " '" + path + "': " + std::strerror(errno);
}

Result<std::string> ReadWholeFile(const std::string& path) {
  FileDescriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) {
    return MakeError(errno == ENOENT ? ErrorCode::kNotFound : ErrorCode::kIo,
                     SystemErrorMessage("cannot open", path));
  }
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot stat", path));
  if (S_ISDIR(info.st_mode)) return MakeError(ErrorCode::kInvalidInput, "'" + path + "' is a directory");
  std::string contents;
  contents.resize(static_cast<size_t>(info.st_size));
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t got = ::read(file.fd, contents.data() + done, contents.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot read", path));
    if (got == 0) break;  // the file shrank while we read it
    done += static_cast<size_t>(got);
  }
  contents.resize(done);
  return contents;
}

Status SyncDirectory(const std::string& directory) {
  FileDescriptor dir{::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (dir.fd < 0) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot open directory", directory));
  if (::fsync(dir.fd) != 0) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot fsync", directory));
  return Status::Ok();
}

Status SyncFilesystem(const std::string& path) {
  FileDescriptor any{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (any.fd < 0) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot open", path));
  if (::syncfs(any.fd) != 0) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot syncfs", path));
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path, std::string_view contents) {
  const std::filesystem::path target(path);
  const std::string directory =
      target.has_parent_path() ? target.parent_path().string() : std::string(".");
  const std::string temp = directory + "/." + target.filename().string() + TempSuffix();
  {
    FileDescriptor file{::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644)};
    if (file.fd < 0) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot write", path));
    size_t done = 0;
    while (done < contents.size()) {
      const ssize_t put = ::write(file.fd, contents.data() + done, contents.size() - done);
      if (put < 0 && errno == EINTR) continue;
      if (put < 0) {
        const std::string message = SystemErrorMessage("cannot write", temp);
        ::unlink(temp.c_str());
        return MakeError(ErrorCode::kIo, message);
      }
      done += static_cast<size_t>(put);
    }
    if (::fsync(file.fd) != 0) {
      const std::string message = SystemErrorMessage("cannot fsync", temp);
      ::unlink(temp.c_str());
      return MakeError(ErrorCode::kIo, message);
    }
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string message = SystemErrorMessage("cannot rename to", path);
    ::unlink(temp.c_str());
    return MakeError(ErrorCode::kIo, message);
  }
  return SyncDirectory(directory);
}

}  // namespace mogra
