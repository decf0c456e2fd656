// An OpenEXR output stream into a growing string: an encoded image is built in memory and then
// written to disk in one atomic call (core/file_io.h). Used by the take store and by the
// transition cost matrix (synth/cost_matrix.cpp); includers link OpenEXR.
#pragma once

#include <OpenEXR/ImfIO.h>

#include <cstdint>
#include <cstring>
#include <string>

namespace mogra {

class ExrMemoryOStream : public Imf::OStream {
 public:
  explicit ExrMemoryOStream(std::string& out) : Imf::OStream("memory"), out_(out) {}
  void write(const char c[], int n) override {
    const size_t end = position_ + static_cast<size_t>(n);
    if (end > out_.size()) out_.resize(end);
    std::memcpy(out_.data() + position_, c, static_cast<size_t>(n));
    position_ = end;
  }
  uint64_t tellp() override { return position_; }
  void seekp(uint64_t pos) override { position_ = static_cast<size_t>(pos); }

 private:
  std::string& out_;
  size_t position_ = 0;
};

}  // namespace mogra
