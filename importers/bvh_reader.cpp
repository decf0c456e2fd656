#include "importers/bvh_reader.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/file_io.h"
#include "core/text.h"

namespace mogra {
namespace {

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}
bool IsBlank(char c) {
  return c == ' ' || c == '\t' || c == '\v' || c == '\f';
}
bool IsNewline(char c) {
  return c == '\n' || c == '\r';
}

// The common case of a motion value, "[-]digits[.digits]" ending at a space or the end, read
// without std::from_chars (a fifth of an import's CPU). When its digits, without the point, form
// an integer m <= 2^24 with d <= 10 of them after the point, m and 10^d are exact floats and one
// IEEE division rounds m / 10^d correctly: the float from_chars returns (Clinger's fast path).
// Returns where the value ends, or nullptr for every other word (exponents, long mantissas,
// junk), which from_chars then reads and judges.
const char* ScanShortDecimal(const char* p, const char* end, float* out) {
  static constexpr float kPowersOfTen[11] = {1e0f, 1e1f, 1e2f, 1e3f, 1e4f, 1e5f,
                                             1e6f, 1e7f, 1e8f, 1e9f, 1e10f};
  constexpr uint32_t kExactLimit = uint32_t{1} << 24;
  const bool negative = p < end && *p == '-';
  if (negative) ++p;
  uint32_t m = 0;
  int digits = 0;
  int after_point = -1;  // -1 until the point
  for (; p < end; ++p) {
    const uint32_t digit = static_cast<uint32_t>(static_cast<unsigned char>(*p)) - '0';
    if (digit < 10) {
      m = m * 10 + digit;
      if (m > kExactLimit) return nullptr;
      ++digits;
      if (after_point >= 0) ++after_point;
    } else if (*p == '.' && after_point < 0) {
      after_point = 0;
    } else {
      break;
    }
  }
  if (digits == 0 || after_point > 10 || (p < end && !IsSpace(*p))) return nullptr;
  float value = static_cast<float>(m);
  if (after_point > 0) value /= kPowersOfTen[after_point];
  *out = negative ? -value : value;
  return p;
}

// A token quoted for a message: printable ASCII as is, anything else as \xNN, at most 32 bytes.
std::string Describe(std::string_view token) {
  if (token.empty()) return "end of file";
  std::string out = "'";
  const size_t shown = std::min<size_t>(token.size(), 32);
  for (size_t i = 0; i < shown; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (token.size() > shown) out += "...";
  out += "'";
  return out;
}

struct OpenBlock {
  int32_t joint;          // -1 for an End Site
  const char* opened_at;  // the ROOT/JOINT/End keyword, for "opened at line N"
  bool has_offset = false;
  bool has_channels = false;
};

class BvhParser {
 public:
  BvhParser(std::string_view text, std::string_view name, const BvhReadOptions& options)
      : begin_(text.data()),
        p_(text.data()),
        end_(text.data() + text.size()),
        name_(name),
        options_(options) {}

  Result<RawBvh> Parse() {
    MOGRA_TRY(CheckEncoding());
    MOGRA_TRY(ParseHierarchy());
    MOGRA_TRY(ParseMotionHeader());
    MOGRA_TRY(ParseFrames());
    return std::move(bvh_);
  }

 private:
  // ---- locations and errors -------------------------------------------------------------
  struct Location {
    size_t line, column;
  };
  // Computed on demand (error paths only): the hot loops never count lines.
  Location LocationOf(const char* at) const {
    size_t line = 1;
    const char* line_start = begin_;
    for (const char* c = begin_; c < at; ++c) {
      if (*c == '\n' || (*c == '\r' && (c + 1 >= end_ || c[1] != '\n'))) {
        ++line;
        line_start = c + 1;
      }
    }
    return {line, static_cast<size_t>(at - line_start) + 1};
  }
  size_t LineOf(const char* at) const { return LocationOf(at).line; }

  Error ErrorAt(const char* at, const std::string& message) const {
    const Location where = LocationOf(at);
    return MakeError(ErrorCode::kInvalidInput, std::string(name_) + ":" +
                                                   std::to_string(where.line) + ":" +
                                                   std::to_string(where.column) + ": " + message);
  }
  Error Expected(const char* at, const std::string& expected, std::string_view found) const {
    return ErrorAt(at, "expected " + expected + ", found " + Describe(found));
  }

  // ---- tokens ----------------------------------------------------------------------------
  void SkipSpace() {
    while (p_ < end_ && IsSpace(*p_)) ++p_;
  }
  // The next whitespace-delimited word; empty at end of file. Leaves p_ after it.
  std::string_view NextWord() {
    SkipSpace();
    const char* start = p_;
    while (p_ < end_ && !IsSpace(*p_)) ++p_;
    return {start, static_cast<size_t>(p_ - start)};
  }
  // The rest of the current line, trimmed (joint names may contain spaces).
  std::string_view RestOfLine() {
    while (p_ < end_ && IsBlank(*p_)) ++p_;
    const char* start = p_;
    while (p_ < end_ && !IsNewline(*p_)) ++p_;
    const char* stop = p_;
    while (stop > start && IsBlank(stop[-1])) --stop;
    return {start, static_cast<size_t>(stop - start)};
  }

  Status CheckEncoding() {
    if (begin_ == end_) return ErrorAt(p_, "empty file: expected HIERARCHY");
    if (end_ - p_ >= 3 && std::memcmp(p_, "\xEF\xBB\xBF", 3) == 0) p_ += 3;  // UTF-8 BOM
    if (end_ - p_ >= 2 &&
        (std::memcmp(p_, "\xFF\xFE", 2) == 0 || std::memcmp(p_, "\xFE\xFF", 2) == 0)) {
      return ErrorAt(p_, "UTF-16 text is not supported: save the file as UTF-8 or ASCII");
    }
    if (const void* nul = std::memchr(p_, '\0', static_cast<size_t>(end_ - p_))) {
      return ErrorAt(static_cast<const char*>(nul),
                     "expected BVH text, found a NUL byte: this is a binary file, not BVH text");
    }
    return Status::Ok();
  }

  // `limit`: the largest magnitude allowed (values stored as float must fit one).
  Result<double> ParseNumberWord(std::string_view what,
                                 double limit = std::numeric_limits<double>::max()) {
    const std::string_view word = NextWord();
    const char* first = word.data();
    const char* last = word.data() + word.size();
    if (first < last && *first == '+') ++first;
    double value = 0.0;
    const auto [stop, ec] = std::from_chars(first, last, value);
    const bool second_sign =
        first > word.data() && first < last && (*first == '-' || *first == '+');
    if (word.empty() || second_sign || ec == std::errc::invalid_argument || stop != last) {
      return Expected(word.data(), std::string(what), word);
    }
    if (ec == std::errc::result_out_of_range || !std::isfinite(value)) {
      return ErrorAt(word.data(),
                     std::string(what) + " must be a finite number, found " + Describe(word));
    }
    if (std::abs(value) > limit) {
      return ErrorAt(
          word.data(),
          std::string(what) + " is out of range for a 32-bit float, found " + Describe(word));
    }
    return value;
  }

  // ---- hierarchy -------------------------------------------------------------------------
  Status ParseHierarchy() {
    const std::string_view first = NextWord();
    if (!EqualsIgnoreCase(first, "HIERARCHY")) return Expected(first.data(), "HIERARCHY", first);
    for (;;) {
      const std::string_view word = NextWord();
      if (EqualsIgnoreCase(word, "ROOT")) {
        MOGRA_TRY(ParseRoot(word.data()));
      } else if (EqualsIgnoreCase(word, "MOTION")) {
        if (bvh_.skeletons.empty()) return Expected(word.data(), "ROOT", word);
        motion_keyword_ = word.data();
        return Status::Ok();
      } else {
        return Expected(word.data(), bvh_.skeletons.empty() ? "ROOT" : "ROOT or MOTION", word);
      }
    }
  }

  Result<int32_t> AddJoint(int32_t parent) {
    std::string_view name = RestOfLine();
    // "JOINT Hips {" on one line: the brace belongs to the block, not the name.
    brace_on_name_line_ = name.size() > 1 && name.back() == '{';
    if (brace_on_name_line_) {
      name.remove_suffix(1);
      while (!name.empty() && IsBlank(name.back())) name.remove_suffix(1);
    }
    if (name.empty() || name == "{") {
      return ErrorAt(name.data(), "expected a joint name, found " +
                                      (name.empty() ? std::string("end of line") : Describe(name)));
    }
    if (name.find_first_of("{}") != std::string_view::npos) {
      return ErrorAt(name.data(), "joint name " + Describe(name) +
                                      " contains a brace, which BVH cannot write back");
    }
    const auto [it, inserted] = names_.emplace(std::string(name), name.data());
    if (!inserted) {
      return ErrorAt(name.data(), "duplicate joint name " + Describe(name) +
                                      " (first defined at line " +
                                      std::to_string(LineOf(it->second)) + ")");
    }
    RawSkeleton& skeleton = bvh_.skeletons.back();
    skeleton.joints.emplace_back();
    skeleton.joints.back().name = std::string(name);
    skeleton.joints.back().parent = parent;
    return static_cast<int32_t>(skeleton.joints.size() - 1);
  }

  Status ExpectOpenBrace() {
    if (brace_on_name_line_) {
      brace_on_name_line_ = false;
      return Status::Ok();
    }
    const std::string_view brace = NextWord();
    if (brace != "{") return Expected(brace.data(), "'{'", brace);
    return Status::Ok();
  }

  Status ParseRoot(const char* keyword) {
    bvh_.skeletons.emplace_back();
    bvh_.first_column.push_back(bvh_.channel_count);
    names_.clear();
    auto root = AddJoint(-1);
    if (!root) return root.error();
    MOGRA_TRY(ExpectOpenBrace());
    // An explicit stack instead of recursion: a 10,000-deep chain must not overflow.
    std::vector<OpenBlock> stack;
    stack.push_back({*root, keyword});
    while (!stack.empty()) {
      const std::string_view word = NextWord();
      OpenBlock& block = stack.back();
      if (word.empty()) {
        return ErrorAt(p_, "unexpected end of file: expected '}' to close " + BlockName(block) +
                               " opened at line " + std::to_string(LineOf(block.opened_at)));
      }
      if (word == "}") {
        if (!block.has_offset) {
          return ErrorAt(word.data(),
                         "expected OFFSET before '}' closing the block opened at line " +
                             std::to_string(LineOf(block.opened_at)));
        }
        stack.pop_back();
      } else if (EqualsIgnoreCase(word, "OFFSET")) {
        if (block.has_offset) return ErrorAt(word.data(), "second OFFSET in the same block");
        glm::dvec3 offset;
        for (int axis = 0; axis < 3; ++axis) {
          auto value = ParseNumberWord("an OFFSET value", std::numeric_limits<float>::max());
          if (!value) return value.error();
          offset[axis] = *value;
        }
        if (block.joint < 0) {
          CurrentSkeleton().joints[end_site_owner_].end_sites.push_back(offset);
        } else {
          CurrentJoint(block).offset = offset;
        }
        block.has_offset = true;
      } else if (EqualsIgnoreCase(word, "CHANNELS")) {
        if (block.joint < 0) return ErrorAt(word.data(), "an End Site cannot have CHANNELS");
        if (block.has_channels) return ErrorAt(word.data(), "second CHANNELS in the same joint");
        MOGRA_TRY(ParseChannels(CurrentJoint(block)));
        block.has_channels = true;
      } else if (EqualsIgnoreCase(word, "JOINT")) {
        if (block.joint < 0) return ErrorAt(word.data(), "an End Site cannot have child joints");
        auto joint = AddJoint(block.joint);
        if (!joint) return joint.error();
        MOGRA_TRY(ExpectOpenBrace());
        stack.push_back({*joint, word.data()});
      } else if (EqualsIgnoreCase(word, "End")) {
        if (block.joint < 0)
          return ErrorAt(word.data(), "an End Site cannot contain another End Site");
        const std::string_view site = NextWord();
        if (!EqualsIgnoreCase(site, "Site"))
          return Expected(site.data(), "'Site' after 'End'", site);
        MOGRA_TRY(ExpectOpenBrace());
        end_site_owner_ = block.joint;
        stack.push_back({-1, word.data()});
      } else if (EqualsIgnoreCase(word, "ROOT") || EqualsIgnoreCase(word, "MOTION")) {
        return ErrorAt(word.data(), "expected '}' to close " + BlockName(block) +
                                        " opened at line " +
                                        std::to_string(LineOf(block.opened_at)) + ", found " +
                                        Describe(word) + " (unbalanced braces)");
      } else {
        return Expected(
            word.data(),
            block.joint < 0 ? "OFFSET or '}'" : "OFFSET, CHANNELS, JOINT, End Site or '}'", word);
      }
    }
    uint32_t channels = 0;
    for (const RawJoint& joint : CurrentSkeleton().joints)
      channels += static_cast<uint32_t>(joint.channels.size());
    bvh_.channel_count += channels;
    return Status::Ok();
  }

  std::string BlockName(const OpenBlock& block) {
    return block.joint < 0 ? std::string("End Site")
                           : "joint " + Describe(CurrentJoint(block).name);
  }

  Status ParseChannels(RawJoint& joint) {
    const std::string_view count_word = NextWord();
    unsigned count = 0;
    const auto [stop, ec] =
        std::from_chars(count_word.data(), count_word.data() + count_word.size(), count);
    if (count_word.empty() || ec != std::errc() || stop != count_word.data() + count_word.size()) {
      return Expected(count_word.data(), "a channel count (0 to 6)", count_word);
    }
    if (count > static_cast<unsigned>(kMaxChannelsPerJoint)) {
      return ErrorAt(count_word.data(),
                     "expected a channel count (0 to 6), found " + Describe(count_word));
    }
    unsigned seen = 0;
    for (unsigned i = 0; i < count; ++i) {
      const std::string_view word = NextWord();
      const auto type = ParseChannelType(word);
      if (!type) {
        return Expected(
            word.data(),
            "a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation; " +
                std::to_string(count) + " declared, " + std::to_string(i) + " given)",
            word);
      }
      const unsigned bit = 1u << static_cast<unsigned>(*type);
      if (seen & bit) {
        return ErrorAt(word.data(),
                       "channel " + Describe(word) + " repeated in joint " + Describe(joint.name));
      }
      seen |= bit;
      joint.channels.push_back(*type);
    }
    return Status::Ok();
  }

  RawSkeleton& CurrentSkeleton() { return bvh_.skeletons.back(); }
  RawJoint& CurrentJoint(const OpenBlock& block) { return CurrentSkeleton().joints[block.joint]; }

  // ---- motion ----------------------------------------------------------------------------
  // Accepts "Frames:" and "Frames :" (the colon as its own word).
  Status ExpectLabel(std::string_view label) {
    std::string_view word = NextWord();
    const char* at = word.data();
    std::string with_colon(label);
    with_colon += ':';
    if (EqualsIgnoreCase(word, with_colon)) return Status::Ok();
    if (EqualsIgnoreCase(word, label)) {
      const char* save = p_;
      word = NextWord();
      if (word == ":") return Status::Ok();
      p_ = save;
    }
    // Built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + std::string(…).
    std::string quoted = "'";
    quoted += with_colon;
    quoted += '\'';
    return Expected(at, quoted, word);
  }

  Status ParseMotionHeader() {
    if (bvh_.channel_count == 0) {
      return ErrorAt(motion_keyword_,
                     "the hierarchy declares no CHANNELS: there is nothing to animate");
    }
    MOGRA_TRY(ExpectLabel("Frames"));
    const std::string_view count_word = NextWord();
    uint64_t frames = 0;
    const auto [stop, ec] =
        std::from_chars(count_word.data(), count_word.data() + count_word.size(), frames);
    if (count_word.empty() || ec != std::errc() || stop != count_word.data() + count_word.size()) {
      return Expected(count_word.data(), "a frame count", count_word);
    }
    if (frames == 0)
      return ErrorAt(count_word.data(), "expected at least one frame, found 'Frames: 0'");
    if (frames > std::numeric_limits<uint32_t>::max()) {
      return ErrorAt(count_word.data(), "frame count " + Describe(count_word) + " is too large");
    }
    frames_word_ = count_word.data();
    bvh_.frame_count = static_cast<uint32_t>(frames);

    const std::string_view frame = NextWord();
    if (!EqualsIgnoreCase(frame, "Frame")) return Expected(frame.data(), "'Frame Time:'", frame);
    MOGRA_TRY(ExpectLabel("Time"));
    SkipSpace();
    const char* time_at = p_;
    auto time = ParseNumberWord("a frame time in seconds");
    if (!time) return time.error();
    if (!(*time > 0.0)) {
      return ErrorAt(time_at, "expected a positive frame time in seconds, found " +
                                  Describe({time_at, static_cast<size_t>(p_ - time_at)}));
    }
    bvh_.frame_time = *time;
    // The frame data starts on the next line.
    while (p_ < end_ && IsBlank(*p_)) ++p_;
    if (p_ < end_ && !IsNewline(*p_)) {
      const char* at = p_;
      const std::string_view rest = RestOfLine();
      return Expected(at, "end of line after the frame time", rest);
    }
    return Status::Ok();
  }

  Status ParseFrames() {
    const uint32_t channels = bvh_.channel_count;
    // Every value takes at least two bytes (a digit and a separator), which bounds how many
    // frames the rest of the file can hold: a lying "Frames:" cannot make us allocate more.
    const size_t remaining = static_cast<size_t>(end_ - p_);
    const size_t max_frames = remaining / (2 * static_cast<size_t>(channels)) + 1;
    const size_t frames = std::min<size_t>(bvh_.frame_count, max_frames);
    bvh_.values.resize(frames * channels);
    float* out = bvh_.values.data();
    for (uint32_t f = 0; f < bvh_.frame_count; ++f) {
      // Skip the rest of the previous line and any blank lines.
      while (p_ < end_ && IsSpace(*p_)) ++p_;
      if (p_ == end_) {
        if (options_.lenient && f > 0) return AcceptFewerFrames(p_, f);
        return MissingFrames(f);
      }
      if (f >= frames) return MissingFrames(f);  // unreachable by the bound above; kept as a guard
      const char* line = p_;
      if (Status parsed = ParseFrameLine(f, out); !parsed) {
        // Lenient: a bad line with no frame line after it starts the trailing text.
        if (!options_.lenient || f == 0 || FrameLineFollows(line)) return parsed;
        AcceptTrailingText(line);
        return AcceptFewerFrames(line, f);
      }
      out += channels;
    }
    SkipSpace();
    if (p_ == end_) return Status::Ok();
    if (!options_.lenient) {
      size_t extra = 0;
      const char* first_extra = p_;
      while (p_ < end_) {
        ++extra;
        while (p_ < end_ && !IsNewline(*p_)) ++p_;
        SkipSpace();
      }
      return ErrorAt(first_extra,
                     "frame count mismatch: 'Frames: " + std::to_string(bvh_.frame_count) +
                         "' (line " + std::to_string(LineOf(frames_word_)) + ") but " +
                         std::to_string(extra) + " more non-empty line(s) follow the last frame");
    }
    // Lenient: whole frame lines after the declared ones are frames too; the first line that is
    // not one starts the trailing text.
    const char* first_extra = p_;
    uint32_t extra = 0;
    std::vector<float> line_values(channels);
    while (p_ < end_ && bvh_.frame_count + extra < std::numeric_limits<uint32_t>::max()) {
      const char* line = p_;
      if (!IsFrameLine(line_values.data())) {
        AcceptTrailingText(line);
        break;
      }
      bvh_.values.insert(bvh_.values.end(), line_values.begin(), line_values.end());
      ++extra;
      SkipSpace();
    }
    if (extra > 0) {
      Warn(first_extra, "'Frames: " + std::to_string(bvh_.frame_count) + "' (line " +
                            std::to_string(LineOf(frames_word_)) + ") but " +
                            std::to_string(extra) + " more frame line(s) follow: imported all " +
                            std::to_string(bvh_.frame_count + extra) + " frames");
      bvh_.frame_count += extra;
    }
    return Status::Ok();
  }

  // One frame line at p_: `channel_count` values, then the end of the line (or of the file).
  // `frame` (0-based) is for the message.
  Status ParseFrameLine(uint32_t frame, float* out) {
    for (uint32_t c = 0; c < bvh_.channel_count; ++c) {
      while (p_ < end_ && IsBlank(*p_)) ++p_;
      if (p_ == end_ || IsNewline(*p_)) return WrongValueCount(frame, c);
      MOGRA_TRY(ParseValue(out++));
    }
    while (p_ < end_ && IsBlank(*p_)) ++p_;
    if (p_ < end_ && !IsNewline(*p_)) return WrongValueCount(frame, bvh_.channel_count);
    return Status::Ok();
  }
  // The same test without a message (messages locate themselves, which costs a pass over the
  // text: trial parses must not pay it per line).
  bool IsFrameLine(float* out) {
    for (uint32_t c = 0; c < bvh_.channel_count; ++c) {
      while (p_ < end_ && IsBlank(*p_)) ++p_;
      if (p_ == end_ || IsNewline(*p_) || ScanValue(out++) != Value::kOk) return false;
    }
    while (p_ < end_ && IsBlank(*p_)) ++p_;
    return p_ == end_ || IsNewline(*p_);
  }

  // Whether a whole frame line starts after `line` (p_ is kept).
  bool FrameLineFollows(const char* line) {
    const char* saved = p_;
    std::vector<float> scratch(bvh_.channel_count);
    p_ = line;
    bool found = false;
    while (!found) {
      while (p_ < end_ && !IsNewline(*p_)) ++p_;
      SkipSpace();
      if (p_ == end_) break;
      found = IsFrameLine(scratch.data());
    }
    p_ = saved;
    return found;
  }

  // ---- --lenient acceptances: each is a warning on the take --------------------------------
  void Warn(const char* at, const std::string& message) {
    const Location where = LocationOf(at);
    bvh_.warnings.push_back(
        BvhWarning{static_cast<uint32_t>(std::min<size_t>(where.line, UINT32_MAX)),
                   std::string(name_) + ":" + std::to_string(where.line) + ":" +
                       std::to_string(where.column) + ": " + message});
  }
  Status AcceptFewerFrames(const char* at, uint32_t found) {
    Warn(at, "'Frames: " + std::to_string(bvh_.frame_count) + "' (line " +
                 std::to_string(LineOf(frames_word_)) + ") but only " + std::to_string(found) +
                 " frame line(s): imported " + std::to_string(found) + " frames");
    bvh_.frame_count = found;
    bvh_.values.resize(static_cast<size_t>(found) * bvh_.channel_count);
    return Status::Ok();
  }
  // Ignores everything from `line` to the end of the file.
  void AcceptTrailingText(const char* line) {
    size_t lines = 0;
    for (p_ = line; p_ < end_;) {
      ++lines;
      while (p_ < end_ && !IsNewline(*p_)) ++p_;
      SkipSpace();
    }
    const char* stop = line;
    while (stop < end_ && !IsNewline(*stop)) ++stop;
    const std::string_view first{line, static_cast<size_t>(std::min<ptrdiff_t>(stop - line, 32))};
    const bool cut_off = lines == 1 && end_ > begin_ && !IsNewline(end_[-1]);
    if (cut_off) {
      Warn(line,
           "the last line is not a whole frame and the file ends without a newline (cut "
           "off while written?): ignored " +
               Describe(first));
    } else {
      Warn(line, "ignored " + std::to_string(lines) +
                     " line(s) of trailing text after the last "
                     "frame, from " +
                     Describe(first));
    }
  }

  enum class Value { kOk, kNotANumber, kOutOfRange, kNotFinite };
  // A number at p_ (advancing past it on success); no message, so that trial parses are cheap.
  Value ScanValue(float* out) {
    const char* first = p_;
    if (*first == '+') {
      ++first;
      if (first < end_ && (*first == '-' || *first == '+')) return Value::kNotANumber;
    }
    if (const char* stop = ScanShortDecimal(first, end_, out)) {
      p_ = stop;
      return Value::kOk;
    }
    const auto [stop, ec] = std::from_chars(first, end_, *out);
    const bool delimited = stop == end_ || IsSpace(*stop);
    if (ec == std::errc::invalid_argument || !delimited) return Value::kNotANumber;
    if (ec == std::errc::result_out_of_range) {
      // Subnormal values (1e-40) underflow float: keep them as the nearest float.
      double wide = 0.0;
      const auto [wide_stop, wide_ec] = std::from_chars(first, stop, wide);
      if (wide_ec != std::errc() || !std::isfinite(wide) ||
          std::abs(wide) > std::numeric_limits<float>::max()) {
        return Value::kOutOfRange;
      }
      (void)wide_stop;
      *out = static_cast<float>(wide);
    } else if (!std::isfinite(*out)) {
      return Value::kNotFinite;
    }
    p_ = stop;
    return Value::kOk;
  }

  Status ParseValue(float* out) {
    switch (ScanValue(out)) {
      case Value::kOk:
        return Status::Ok();
      case Value::kNotANumber:
        return BadValue("expected a number");
      case Value::kOutOfRange:
        return BadValue("value out of range for a 32-bit float");
      case Value::kNotFinite:
        return BadValue("expected a finite number (NaN and infinity are not motion)");
    }
    return BadValue("expected a number");
  }

  Error BadValue(const std::string& what) {
    const char* stop = p_;
    while (stop < end_ && !IsSpace(*stop)) ++stop;
    return ErrorAt(p_, what + ", found " + Describe({p_, static_cast<size_t>(stop - p_)}));
  }

  Error MissingFrames(uint32_t found) const {
    return ErrorAt(p_, "unexpected end of file: 'Frames: " + std::to_string(bvh_.frame_count) +
                           "' (line " + std::to_string(LineOf(frames_word_)) + ") but only " +
                           std::to_string(found) +
                           " frame line(s) found (truncated file or frame count mismatch)");
  }

  Error WrongValueCount(uint32_t frame, uint32_t found) {
    if (found < bvh_.channel_count) {
      return ErrorAt(p_, "frame " + std::to_string(frame + 1) + " has " + std::to_string(found) +
                             " values, expected " + std::to_string(bvh_.channel_count) +
                             " (one per channel)");
    }
    // Count what is left on the line for the message.
    size_t total = found;
    const char* scan = p_;
    while (scan < end_ && !IsNewline(*scan)) {
      while (scan < end_ && IsBlank(*scan)) ++scan;
      if (scan == end_ || IsNewline(*scan)) break;
      ++total;
      while (scan < end_ && !IsSpace(*scan)) ++scan;
    }
    return ErrorAt(p_, "frame " + std::to_string(frame + 1) + " has " + std::to_string(total) +
                           " values, expected " + std::to_string(bvh_.channel_count) +
                           " (one per channel)");
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  std::string_view name_;
  const BvhReadOptions options_;
  RawBvh bvh_;
  std::unordered_map<std::string, const char*> names_;  // joint name → where it was defined
  int32_t end_site_owner_ = -1;
  bool brace_on_name_line_ = false;
  const char* motion_keyword_ = nullptr;
  const char* frames_word_ = nullptr;
};

}  // namespace

Result<RawBvh> ParseBvh(std::string_view text, std::string_view name,
                        const BvhReadOptions& options) {
  return BvhParser(text, name, options).Parse();
}

Result<RawBvh> ReadBvhFile(const std::string& path, const BvhReadOptions& options) {
  auto text = ReadWholeFile(path);
  if (!text) return text.error();
  return ParseBvh(*text, path, options);
}

}  // namespace mogra
