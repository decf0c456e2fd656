#include "core/file_io.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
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

namespace fs = std::filesystem;

// The target without trailing separators ("screen/" → "screen"), absolute, so that its parent and
// name are well defined.
fs::path NormalTarget(const std::string& target) {
  fs::path path = fs::absolute(fs::path(target)).lexically_normal();
  if (!path.has_filename() && path.has_parent_path() && path != path.root_path())
    path = path.parent_path();
  return path;
}

std::string StagingPrefix(const fs::path& target) {
  return "." + target.filename().string() + ".partial-";
}
std::string ReplacedPrefix(const fs::path& target) {
  return "." + target.filename().string() + ".replaced-";
}

// Staging or replaced directories of `target` left by processes that no longer run.
void RemoveStaleStaging(const fs::path& target) {
  std::error_code ec;
  const std::string prefixes[] = {StagingPrefix(target), ReplacedPrefix(target)};
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    for (const std::string& prefix : prefixes) {
      if (name.rfind(prefix, 0) != 0) continue;
      const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
      if (pid > 0 && pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
        stale.push_back(entry.path());
    }
  }
  for (const fs::path& path : stale) fs::remove_all(path, ec);
}

}  // namespace

Result<StagedDirectory> StagedDirectory::Create(const std::string& target) {
  const fs::path normal = NormalTarget(target);
  if (!normal.has_filename() || normal.filename() == "." || normal.filename() == "..") {
    return MakeError(ErrorCode::kInvalidInput, "'" + target + "' cannot be an output directory");
  }
  std::error_code ec;
  fs::create_directories(normal.parent_path(), ec);
  if (ec)
    return MakeError(ErrorCode::kIo,
                     "cannot create '" + normal.parent_path().string() + "': " + ec.message());
  if (fs::exists(normal, ec) && !fs::is_directory(normal, ec)) {
    return MakeError(ErrorCode::kInvalidInput, "'" + target + "' exists and is not a directory");
  }
  RemoveStaleStaging(normal);
  const std::string staging =
      (normal.parent_path() /
       (StagingPrefix(normal) + std::to_string(::getpid()) + TempSuffix().substr(4)))
          .string();
  if (::mkdir(staging.c_str(), 0755) != 0)
    return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot create", staging));
  return StagedDirectory(normal.string(), staging);
}

StagedDirectory::StagedDirectory(StagedDirectory&& other) noexcept
    : target_(std::move(other.target_)),
      staging_(std::move(other.staging_)),
      published_(other.published_) {
  other.published_ = true;  // the moved-from object owns nothing
}

StagedDirectory::~StagedDirectory() {
  if (published_ || staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

Status StagedDirectory::Publish() {
  MOGRA_TRY(SyncDirectory(staging_));
  const std::string parent = fs::path(target_).parent_path().string();
  std::error_code ec;
  if (!fs::exists(target_, ec)) {
    if (::rename(staging_.c_str(), target_.c_str()) != 0) {
      return MakeError(ErrorCode::kIo,
                       SystemErrorMessage("cannot rename '" + staging_ + "' to", target_));
    }
    published_ = true;
    return SyncDirectory(parent);
  }
  // Swap the complete new directory with the old one in one step; the old contents end up under
  // the staging name and are removed.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS) {
      return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot replace", target_));
    }
    // No RENAME_EXCHANGE on this filesystem: move the old directory aside first. A crash between
    // the two renames leaves the target absent (never half written) and both directories hidden.
    const std::string replaced =
        (fs::path(parent) /
         (ReplacedPrefix(fs::path(target_)) + std::to_string(::getpid()) + TempSuffix().substr(4)))
            .string();
    if (::rename(target_.c_str(), replaced.c_str()) != 0)
      return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot replace", target_));
    if (::rename(staging_.c_str(), target_.c_str()) != 0) {
      const Error error = MakeError(ErrorCode::kIo, SystemErrorMessage("cannot replace", target_));
      (void)::rename(replaced.c_str(), target_.c_str());
      return error;
    }
    published_ = true;
    MOGRA_TRY(SyncDirectory(parent));
    fs::remove_all(replaced, ec);
    return Status::Ok();
  }
  published_ = true;
  MOGRA_TRY(SyncDirectory(parent));
  fs::remove_all(staging_, ec);  // now the old contents
  return Status::Ok();
}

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
  if (::fstat(file.fd, &info) != 0)
    return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot stat", path));
  if (S_ISDIR(info.st_mode))
    return MakeError(ErrorCode::kInvalidInput, "'" + path + "' is a directory");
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
  if (dir.fd < 0)
    return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot open directory", directory));
  if (::fsync(dir.fd) != 0)
    return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot fsync", directory));
  return Status::Ok();
}

Status SyncFilesystem(const std::string& path) {
  FileDescriptor any{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (any.fd < 0) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot open", path));
  if (::syncfs(any.fd) != 0)
    return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot syncfs", path));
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
        const std::string message = SystemErrorMessage("cannot write", path);
        ::unlink(temp.c_str());
        return MakeError(ErrorCode::kIo, message);
      }
      done += static_cast<size_t>(put);
    }
    if (::fsync(file.fd) != 0) {
      const std::string message = SystemErrorMessage("cannot fsync", path);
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
