#include "importers/fbx_preflight.h"

#include <libdeflate.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace mogra {
namespace {

// Deflate's largest ratio: a 258-byte match costs at least two bits of a 1032:1 stream.
constexpr uint64_t kMaxDeflateRatio = 1032;
constexpr std::string_view kBinaryMagic = "Kaydara FBX Binary";
constexpr size_t kBinaryHeader = 27;  // magic, padding, 0x1a 0x00, uint32 version

// Where a walker stands: the keys from the top record down to the current one.
class KeyPath {
 public:
  bool Push(std::string_view key) {
    if (keys_.size() >= kFbxMaxDepth) return false;
    keys_.push_back(key);
    return true;
  }
  void Pop() { keys_.pop_back(); }
  // True when the path is exactly `expected`, top first.
  bool Is(std::initializer_list<std::string_view> expected) const {
    return std::equal(keys_.begin(), keys_.end(), expected.begin(), expected.end());
  }

 private:
  std::vector<std::string_view> keys_;
};

// One animation curve as the file stores it; `where` is its byte offset (binary) or the offset
// of its key (ASCII), turned into a location only for a message.
struct Curve {
  int64_t id = 0;
  size_t where = 0;
  std::vector<int64_t> times;
  std::vector<float> values;
};

// The animation stacks' time ranges (FBX ticks), as assimp's ConvertAnimationStack takes them.
struct StackTimes {
  std::optional<int64_t> start, stop;
};

// What the limits need from a file, reported by either walker as it meets each record (binary)
// or key (ASCII) and each of its properties: the curves, how many connections use each object
// (a curve connected to several curve nodes is converted once per connection), and the
// animation stacks' LocalStart and LocalStop (their own, else their property template's).
class Collector {
 public:
  enum class Array { kNone, kKeyTimes, kKeyValues };

  void Begin(const KeyPath& keys, size_t where) {
    if (keys.Is({"Objects", "AnimationCurve"})) curves_.push_back(Curve{0, where, {}, {}});
    if (keys.Is({"Objects", "AnimationStack"})) stacks_.emplace_back();
    if (keys.Is({"Definitions", "ObjectType"})) object_type_ = {};
    if (InStackProperty(keys)) property_ = {};
  }

  void String(const KeyPath& keys, size_t index, std::string_view value) {
    if (index != 0) return;
    if (keys.Is({"Definitions", "ObjectType"})) object_type_ = value;
    if (InStackProperty(keys)) property_ = value;
  }

  void Int(const KeyPath& keys, size_t index, int64_t value) {
    if (keys.Is({"Objects", "AnimationCurve"}) && index == 0 && !curves_.empty()) {
      curves_.back().id = value;
    } else if (keys.Is({"Connections", "C"}) && index == 1) {
      ++uses_[value];
    } else if (index == 4 && (property_ == "LocalStart" || property_ == "LocalStop")) {
      StackTimes* times = nullptr;
      if (keys.Is({"Objects", "AnimationStack", "Properties70", "P"}) && !stacks_.empty()) {
        times = &stacks_.back();
      } else if (keys.Is({"Definitions", "ObjectType", "PropertyTemplate", "Properties70", "P"}) &&
                 object_type_ == "AnimationStack") {
        times = &template_;
      }
      if (times) (property_ == "LocalStart" ? times->start : times->stop) = value;
    }
  }

  // Which array the current record's property `index` is (binary KeyTime, KeyValueFloat).
  Array ArrayOf(const KeyPath& keys, size_t index) const {
    if (index != 0 || curves_.empty()) return Array::kNone;
    if (keys.Is({"Objects", "AnimationCurve", "KeyTime"})) return Array::kKeyTimes;
    if (keys.Is({"Objects", "AnimationCurve", "KeyValueFloat"})) return Array::kKeyValues;
    return Array::kNone;
  }
  // An element of an ASCII array (`KeyTime: *N { a: … }`), or of none.
  Array ElementOf(const KeyPath& keys) const {
    if (curves_.empty()) return Array::kNone;
    if (keys.Is({"Objects", "AnimationCurve", "KeyTime", "a"})) return Array::kKeyTimes;
    if (keys.Is({"Objects", "AnimationCurve", "KeyValueFloat", "a"})) return Array::kKeyValues;
    return Array::kNone;
  }
  Curve& curve() { return curves_.back(); }

  // The limit on interpolated keys, over every curve; `locate` turns an offset into "byte N" or
  // "line N".
  template <class Locate>
  Status CheckCurves(const std::string& path, Locate locate) const;

 private:
  static bool InStackProperty(const KeyPath& keys) {
    return keys.Is({"Objects", "AnimationStack", "Properties70", "P"}) ||
           keys.Is({"Definitions", "ObjectType", "PropertyTemplate", "Properties70", "P"});
  }
  // The widest window any stack converts its curves in, as assimp's GetRotationKeyframeList
  // bounds it (10000 ticks either side); a stack without LocalStart and LocalStop takes every
  // time. Empty when there is no stack: then assimp converts no curve.
  std::optional<FbxTimeWindow> Window() const;

  std::vector<Curve> curves_;
  std::unordered_map<int64_t, uint32_t> uses_;
  std::vector<StackTimes> stacks_;
  StackTimes template_;
  std::string_view object_type_, property_;
};

std::string LineOf(std::string_view text, size_t at) {
  return "line " + std::to_string(1 + std::count(text.begin(), text.begin() + at, '\n'));
}

Error Refuse(const std::string& path, const std::string& where, const std::string& what) {
  return MakeError(ErrorCode::kInvalidInput, path + ": " + where + ": " + what +
                                                 " (refused before assimp reads it: "
                                                 "docs/import.md, FBX limits)");
}

// ---------------------------------------------------------------------------------------------
// Binary FBX: node records (end offset, property count, property bytes, name, properties,
// nested records, a null record), as assimp's FBXBinaryTokenizer reads them.

class BinaryWalker {
 public:
  BinaryWalker(std::span<const unsigned char> bytes, const std::string& path, Collector& out)
      : bytes_(bytes), path_(path), out_(out) {}

  Status Run() {
    if (bytes_.size() < kBinaryHeader) return Fail(0, "a binary FBX header is 27 bytes");
    const uint32_t version = Read32(23);
    word_ = version >= 7500 ? 8 : 4;
    size_t cursor = kBinaryHeader;
    while (cursor < bytes_.size()) {
      bool null_record = false;
      MOGRA_TRY(Record(cursor, bytes_.size(), null_record));
      if (null_record) break;
    }
    return Status::Ok();
  }

 private:
  uint32_t Read32(size_t at) const {
    uint32_t v;
    std::memcpy(&v, bytes_.data() + at, 4);
    return v;
  }
  uint64_t ReadWord(size_t at) const {
    if (word_ == 4) return Read32(at);
    uint64_t v;
    std::memcpy(&v, bytes_.data() + at, 8);
    return v;
  }
  Error Fail(size_t at, const std::string& what) const {
    return Refuse(path_, "byte " + std::to_string(at), what);
  }

  // The record at `cursor`, which must end by `limit`; advances `cursor` past it.
  Status Record(size_t& cursor, size_t limit, bool& null_record) {
    const size_t start = cursor;
    const size_t header = 3 * word_ + 1;
    if (limit - cursor < header) return Fail(start, "a record header runs past its parent's end");
    const uint64_t end = ReadWord(cursor);
    const uint64_t property_count = ReadWord(cursor + word_);
    const uint64_t property_bytes = ReadWord(cursor + 2 * word_);
    const size_t name_length = bytes_[cursor + 3 * word_];
    cursor += header;
    if (end == 0) {  // the null record that closes a list
      null_record = true;
      return Status::Ok();
    }
    if (end > limit || end < cursor + name_length) {
      return Fail(start, "the record ends at byte " + std::to_string(end) +
                             ", outside its parent (bytes " + std::to_string(start) + " to " +
                             std::to_string(limit) + ")");
    }
    const std::string_view name(reinterpret_cast<const char*>(bytes_.data() + cursor), name_length);
    cursor += name_length;
    if (property_bytes > end - cursor) {
      return Fail(start, "record '" + std::string(name) + "' has more property bytes (" +
                             std::to_string(property_bytes) + ") than it holds");
    }
    if (!keys_.Push(name)) {
      return Fail(start, "records nest deeper than " + std::to_string(kFbxMaxDepth));
    }
    out_.Begin(keys_, start);
    const size_t properties_end = cursor + property_bytes;
    MOGRA_TRY(Properties(start, name, property_count, cursor, properties_end));
    if (cursor != properties_end) {
      return Fail(start, "record '" + std::string(name) + "': its properties end at byte " +
                             std::to_string(cursor) + ", not at " + std::to_string(properties_end));
    }
    if (cursor < end) {  // nested records, then a null record of `header` zero bytes
      if (end - cursor < header) return Fail(start, "a nested list has no closing null record");
      while (cursor < end - header) {
        bool nested_null = false;
        MOGRA_TRY(Record(cursor, end - header, nested_null));
        if (nested_null) return Fail(cursor - header, "a null record before the list's end");
      }
      for (size_t i = 0; i < header; ++i) {
        if (bytes_[cursor + i] != 0)
          return Fail(cursor, "a nested list's closing record is not null");
      }
      cursor += header;
    }
    if (cursor != end) {
      return Fail(start, "record '" + std::string(name) + "' ends at byte " + std::to_string(end) +
                             ", but its contents end at " + std::to_string(cursor));
    }
    keys_.Pop();
    return Status::Ok();
  }

  Status Properties(size_t record, std::string_view name, uint64_t count, size_t& cursor,
                    size_t end) {
    for (uint64_t p = 0; p < count; ++p) {
      if (cursor >= end) {
        return Fail(record,
                    "record '" + std::string(name) + "' has fewer properties than it claims");
      }
      const char type = static_cast<char>(bytes_[cursor++]);
      size_t scalar = 0;
      switch (type) {
        case 'C':
          scalar = 1;
          break;
        case 'Y':
          scalar = 2;
          break;
        case 'I':
        case 'F':
          scalar = 4;
          break;
        case 'D':
        case 'L':
          scalar = 8;
          break;
        case 'S':
        case 'R': {
          if (end - cursor < 4) return Fail(cursor, "a string property runs past its record");
          const uint32_t length = Read32(cursor);
          cursor += 4;
          if (length > end - cursor) return Fail(cursor, "a string property runs past its record");
          if (type == 'S') {
            out_.String(keys_, p, {reinterpret_cast<const char*>(bytes_.data() + cursor), length});
          }
          cursor += length;
          continue;
        }
        case 'f':
        case 'd':
        case 'l':
        case 'i':
        case 'b':
        case 'c': {
          MOGRA_TRY(Array(type, cursor, end, out_.ArrayOf(keys_, p)));
          continue;
        }
        default:
          return Fail(cursor - 1, std::string("unknown property type '") +
                                      (type >= 32 && type < 127 ? std::string(1, type) : "?") +
                                      "' in record '" + std::string(name) + "'");
      }
      if (end - cursor < scalar) return Fail(cursor, "a property runs past its record");
      if (type == 'L') {
        int64_t value;
        std::memcpy(&value, bytes_.data() + cursor, 8);
        out_.Int(keys_, p, value);
      }
      cursor += scalar;
    }
    return Status::Ok();
  }

  // An array property: count, encoding (0 raw, 1 zlib), stored length, data; decoded into the
  // current curve when it is its key times or values (`use`).
  Status Array(char type, size_t& cursor, size_t end, Collector::Array use) {
    const size_t at = cursor;
    if (end - cursor < 12) return Fail(at, "an array header runs past its record");
    const uint64_t count = Read32(cursor);
    const uint32_t encoding = Read32(cursor + 4);
    const uint64_t stored = Read32(cursor + 8);
    cursor += 12;
    const uint64_t stride = (type == 'd' || type == 'l') ? 8 : (type == 'b' || type == 'c') ? 1 : 4;
    const uint64_t size = count * stride;
    if (stored > end - cursor) return Fail(at, "an array's data runs past its record");
    if (encoding == 0 && size != stored) {
      return Fail(at, "an array of " + std::to_string(count) + " elements stores " +
                          std::to_string(stored) + " bytes, not " + std::to_string(size));
    }
    if (encoding == 1 && size > kMaxDeflateRatio * stored) {
      return Fail(at, "a compressed array claims " + std::to_string(count) + " elements from " +
                          std::to_string(stored) + " bytes, more than deflate can hold (1032:1)");
    }
    if (encoding > 1)
      return Fail(at, "an array's encoding is " + std::to_string(encoding) + ", not 0 or 1");
    const unsigned char* data = bytes_.data() + cursor;
    cursor += stored;
    // An empty array leaves the curve's keys empty (and a null buffer must not reach memcpy).
    if (use == Collector::Array::kNone || count == 0) return Status::Ok();
    if (encoding == 1) {
      inflated_.resize(size);
      if (!decompressor_) decompressor_.reset(libdeflate_alloc_decompressor());
      size_t actual = 0;
      if (!decompressor_ ||
          libdeflate_zlib_decompress(decompressor_.get(), data, stored, inflated_.data(), size,
                                     &actual) != LIBDEFLATE_SUCCESS ||
          actual != size) {
        return Fail(at, "a compressed array does not inflate to its " + std::to_string(count) +
                            " elements");
      }
      data = inflated_.data();
    }
    Curve& curve = out_.curve();
    if (use == Collector::Array::kKeyTimes) {
      if (type != 'l') return Status::Ok();  // assimp refuses it
      curve.times.resize(count);
      std::memcpy(curve.times.data(), data, size);
    } else if (type == 'f') {
      curve.values.resize(count);
      std::memcpy(curve.values.data(), data, size);
    } else if (type == 'd') {  // assimp reads double values as floats
      curve.values.resize(count);
      for (uint64_t i = 0; i < count; ++i) {
        double v;
        std::memcpy(&v, data + i * 8, 8);
        curve.values[i] = static_cast<float>(v);
      }
    }
    return Status::Ok();
  }

  struct FreeDecompressor {
    void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
  };

  std::span<const unsigned char> bytes_;
  const std::string& path_;
  Collector& out_;
  size_t word_ = 4;
  KeyPath keys_;
  // One per file, made at the first compressed key array, with its output buffer.
  std::unique_ptr<libdeflate_decompressor, FreeDecompressor> decompressor_;
  std::vector<unsigned char> inflated_;
};

// ---------------------------------------------------------------------------------------------
// ASCII FBX: `Key: data, data {` … `}`, with ';' comments and "quoted" strings, as assimp's
// FBXTokenizer and FBXParser read it. An array is `Key: *N { a: v, v, … }`.

class AsciiWalker {
 public:
  AsciiWalker(std::string_view text, const std::string& path, Collector& out)
      : text_(text), path_(path), out_(out) {}

  Status Run() {
    std::vector<size_t> opens;  // where each open scope began, for "never closed" messages
    bool pending_key = false;   // a key whose data may be followed by a scope
    while (true) {
      const Token token = Next();
      if (token.kind == Token::kEnd) break;
      switch (token.kind) {
        case Token::kKey:
          if (pending_key) keys_.Pop();
          if (!keys_.Push(token.text)) {
            return Fail(token.at, "scopes nest deeper than " + std::to_string(kFbxMaxDepth));
          }
          pending_key = true;
          data_index_ = 0;
          out_.Begin(keys_, token.at);
          break;
        case Token::kData:
          MOGRA_TRY(Data(token));
          break;
        case Token::kOpen:
          if (!pending_key) return Fail(token.at, "'{' without a key before it");
          pending_key = false;
          opens.push_back(token.at);
          break;
        case Token::kClose:
          if (pending_key) keys_.Pop();
          pending_key = false;
          if (opens.empty()) return Fail(token.at, "'}' without a '{' before it");
          opens.pop_back();
          keys_.Pop();
          break;
        case Token::kEnd:
          break;
      }
    }
    if (!opens.empty()) return Fail(opens.back(), "this '{' is never closed");
    return Status::Ok();
  }

 private:
  struct Token {
    enum Kind { kKey, kData, kOpen, kClose, kEnd } kind = kEnd;
    std::string_view text;
    size_t at = 0;
  };

  static bool Separator(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ',' || c == '{' || c == '}' ||
           c == ';' || c == ':' || c == '"';
  }

  Token Next() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == ';') {  // a comment, to the end of the line
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ',') {
        ++pos_;
      } else {
        break;
      }
    }
    if (pos_ >= text_.size()) return {};
    const size_t at = pos_;
    const char c = text_[pos_];
    if (c == '{') return ++pos_, Token{Token::kOpen, text_.substr(at, 1), at};
    if (c == '}') return ++pos_, Token{Token::kClose, text_.substr(at, 1), at};
    if (c == '"') {
      const size_t close = text_.find('"', at + 1);
      pos_ = close == std::string_view::npos ? text_.size() : close + 1;
      return Token{Token::kData, text_.substr(at, pos_ - at), at};
    }
    if (c == ':') return ++pos_, Token{Token::kData, text_.substr(at, 1), at};
    while (pos_ < text_.size() && !Separator(text_[pos_])) ++pos_;
    const std::string_view word = text_.substr(at, pos_ - at);
    if (pos_ < text_.size() && text_[pos_] == ':') {
      ++pos_;
      return Token{Token::kKey, word, at};
    }
    return Token{Token::kData, word, at};
  }

  Status Data(const Token& token) {
    const size_t index = data_index_++;
    if (!token.text.empty() && token.text[0] == '*') {  // an array's element count
      uint64_t count = 0;
      const auto [end, ec] =
          std::from_chars(token.text.data() + 1, token.text.data() + token.text.size(), count);
      const std::string_view digits = token.text.substr(1, 32);
      if (ec != std::errc() || end != token.text.data() + token.text.size()) {
        return Fail(token.at, "expected an array's element count after '*', found '" +
                                  std::string(digits) + "'");
      }
      if (count > text_.size() - pos_) {
        return Fail(token.at, "an array claims " + std::string(digits) +
                                  " elements, more than the rest of the file holds");
      }
      return Status::Ok();
    }
    std::string_view text = token.text;
    if (text.size() >= 2 && text.front() == '"' && text.back() == '"') {
      out_.String(keys_, index, text.substr(1, text.size() - 2));
      return Status::Ok();
    }
    int64_t integer = 0;
    const bool is_integer = Int(text, integer);
    switch (out_.ElementOf(keys_)) {
      case Collector::Array::kKeyTimes:
        if (is_integer) out_.curve().times.push_back(integer);
        break;
      case Collector::Array::kKeyValues: {
        double v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec == std::errc()) out_.curve().values.push_back(static_cast<float>(v));
        break;
      }
      case Collector::Array::kNone:
        if (is_integer) out_.Int(keys_, index, integer);
        break;
    }
    return Status::Ok();
  }

  static bool Int(std::string_view text, int64_t& value) {
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    return ec == std::errc();
  }

  Error Fail(size_t at, const std::string& what) const {
    return Refuse(path_, LineOf(text_, at), what);
  }

  std::string_view text_;
  const std::string& path_;
  Collector& out_;
  size_t pos_ = 0;
  size_t data_index_ = 0;
  KeyPath keys_;
};

std::optional<FbxTimeWindow> Collector::Window() const {
  if (stacks_.empty()) return std::nullopt;
  constexpr int64_t kMin = std::numeric_limits<int64_t>::min();
  constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
  int64_t first = kMax, last = kMin;
  for (const StackTimes& stack : stacks_) {
    const int64_t start = stack.start.value_or(template_.start.value_or(0));
    const int64_t stop = stack.stop.value_or(template_.stop.value_or(0));
    if (start == 0 && stop == 0) return FbxTimeWindow{kMin, kMax};
    first = std::min(first, start);
    last = std::max(last, stop);
  }
  constexpr int64_t kMargin = 10000;  // assimp's "breathing room for rounding errors"
  return FbxTimeWindow{first < kMin + kMargin ? kMin : first - kMargin,
                       last > kMax - kMargin ? kMax : last + kMargin};
}

template <class Locate>
Status Collector::CheckCurves(const std::string& path, Locate locate) const {
  const std::optional<FbxTimeWindow> window = Window();
  if (!window) return Status::Ok();
  uint64_t total = 0;
  for (const Curve& curve : curves_) {
    const auto use = uses_.find(curve.id);
    const uint64_t uses = use == uses_.end() ? 1 : std::max<uint32_t>(use->second, 1);
    const uint64_t left = kFbxMaxInterpolatedKeys - total;
    const FbxInsertedKeys keys =
        FbxInterpolatedRotationKeys(curve.times, curve.values, *window, left / uses);
    if (keys.count * uses > left) {
      const size_t k = keys.at_key;
      char values[96];
      std::snprintf(values, sizeof values, "from %.9g to %.9g", curve.values[k - 1],
                    curve.values[k]);
      return Refuse(path, locate(curve.where),
                    "AnimationCurve " + std::to_string(curve.id) + ": between keys " +
                        std::to_string(k - 1) + " and " + std::to_string(k) + " its value goes " +
                        values +
                        "; assimp 5.2 inserts a key every 179 degrees of such a jump, and would "
                        "insert more than " +
                        std::to_string(kFbxMaxInterpolatedKeys) + " in all");
    }
    total += keys.count * uses;
  }
  return Status::Ok();
}

}  // namespace

FbxInsertedKeys FbxInterpolatedRotationKeys(std::span<const int64_t> times,
                                            std::span<const float> values, FbxTimeWindow window,
                                            uint64_t budget) {
  const size_t n = std::min(times.size(), values.size());
  FbxInsertedKeys inserted;
  if (n < 2) return inserted;
  // The loop of assimp 5.2.5's FBXConverter::GetRotationKeyframeList as Debian's libassimp.so.5
  // runs it (read from its machine code: the step is a double, over the absolute difference),
  // with x86-64's wrapping integer arithmetic and its conversion of an out-of-range double to
  // INT64_MIN, so that a step that rounds to nothing stalls here as it does there.
  const auto wrap = [](uint64_t v) { return static_cast<int64_t>(v); };
  const auto to_int64 = [](double v) {
    return std::abs(v) < 9.2e18 ? static_cast<int64_t>(v) : std::numeric_limits<int64_t>::min();
  };
  int64_t tp = times[0];
  float vp = values[0];
  int64_t tc = times[1];
  float vc = values[1];
  for (size_t k = 1; k < n; ++k) {
    while (std::abs(vc - vp) >= 180.0f) {
      const double dt =
          static_cast<double>(wrap(static_cast<uint64_t>(tc) - static_cast<uint64_t>(tp)));
      const double step = std::floor(dt / static_cast<double>(std::abs(vc - vp)) * 179.0);
      const int64_t tnew = wrap(static_cast<uint64_t>(tp) + static_cast<uint64_t>(to_int64(step)));
      if (tnew < window.first || tnew > window.last) break;
      if (++inserted.count > budget) {
        inserted.at_key = k;
        return inserted;
      }
      vp = vp + (vc - vp) * static_cast<float>(step / dt);
      tp = tnew;
    }
    if (k + 1 < n) {
      tp = tc;
      vp = vc;
      tc = times[k + 1];
      vc = values[k + 1];
    }
  }
  return inserted;
}

Status PreflightFbx(std::span<const unsigned char> bytes, const std::string& path) {
  Collector collected;
  const bool binary = bytes.size() >= kBinaryMagic.size() &&
                      std::memcmp(bytes.data(), kBinaryMagic.data(), kBinaryMagic.size()) == 0;
  if (binary) {
    MOGRA_TRY(BinaryWalker(bytes, path, collected).Run());
    return collected.CheckCurves(path, [](size_t at) { return "byte " + std::to_string(at); });
  }
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  MOGRA_TRY(AsciiWalker(text, path, collected).Run());
  return collected.CheckCurves(path, [text](size_t at) { return LineOf(text, at); });
}

}  // namespace mogra
