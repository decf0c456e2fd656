// A small tmpfs for the full-disk and read-only tests (tests/db storage failures, the annotator's
// writes): mounted on a fresh directory, filled up on demand, remounted read-only (chmod does
// not stop root). Mounting needs root (CI is root); ok() is false otherwise and why() says so.
#pragma once

#include <sys/mount.h>
#include <sys/statvfs.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/test_support.h"

namespace mogra::test {

// A tmpfs of a given size on a fresh directory, unmounted when the object dies.
class Tmpfs {
 public:
  explicit Tmpfs(size_t bytes) : path_(dir_.path() / "mnt") {
    std::filesystem::create_directories(path_);
    const std::string options = "size=" + std::to_string(bytes);
    if (::mount("tmpfs", path_.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      why_ = std::string("cannot mount a tmpfs (") + std::strerror(errno) + "): needs root";
      return;
    }
    mounted_ = true;
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
  }
  bool ok() const { return mounted_; }
  const std::string& why() const { return why_; }
  const std::filesystem::path& path() const { return path_; }

  bool SetReadOnly(bool read_only) {
    const unsigned long flags = MS_REMOUNT | (read_only ? MS_RDONLY : 0);
    return ::mount(nullptr, path_.c_str(), nullptr, flags, nullptr) == 0;
  }
  size_t Free() const {
    struct statvfs s {};
    ::statvfs(path_.c_str(), &s);
    return static_cast<size_t>(s.f_bavail) * s.f_frsize;
  }
  // Takes all the free space but `leave` bytes.
  void Fill(size_t leave) {
    const size_t free = Free();
    std::ofstream filler(path_ / "filler", std::ios::binary | std::ios::app);
    const std::string block(4096, 'x');
    for (size_t written = 0; written + leave + block.size() <= free && filler;
         written += block.size())
      filler.write(block.data(), static_cast<std::streamsize>(block.size()));
  }
  void Unfill() { std::filesystem::remove(path_ / "filler"); }

 private:
  TempDir dir_;
  std::filesystem::path path_;
  bool mounted_ = false;
  std::string why_;
};

}  // namespace mogra::test
