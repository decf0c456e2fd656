// RFC 4180 CSV records with the offset of every field, and the line and column of an offset: what
// the CSV readers (label tracks, `mogra takes meta`) share, so that their messages say
// file:line:column. Quoted fields may hold commas, "" and line breaks; CRLF, LF or CR line ends,
// a UTF-8 byte-order mark, blank lines and '#' comment lines between records are accepted;
// unquoted fields are trimmed of spaces and tabs.
#pragma once

#include <algorithm>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/result.h"

namespace mogra::csv {

inline bool IsBlank(char c) {
  return c == ' ' || c == '\t';
}
inline bool IsLineEnd(char c) {
  return c == '\r' || c == '\n';
}
inline size_t SkipBom(std::string_view t) {
  return t.starts_with("\xEF\xBB\xBF") ? 3 : 0;
}

// Text for a message: printable ASCII as is, anything else as \xNN, at most `limit` bytes.
inline std::string Escape(std::string_view text, size_t limit) {
  std::string out;
  for (size_t i = 0; i < std::min(text.size(), limit); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char kHex[] = "0123456789abcdef";
      out += {'\\', 'x', kHex[c >> 4], kHex[c & 15]};
    }
  }
  return out + (text.size() > limit ? "..." : "");
}
inline std::string Describe(std::string_view token) {
  return "'" + Escape(token, 40) + "'";
}

// Line starts, so that each of many rows finds its line by binary search.
class LineMap {
 public:
  explicit LineMap(std::string_view text) {
    for (size_t i = 0; i < text.size(); ++i) {
      const bool crlf = text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n';
      if (IsLineEnd(text[i]) && !crlf) starts_.push_back(i + 1);
    }
  }
  size_t Line(size_t offset) const {
    return static_cast<size_t>(std::upper_bound(starts_.begin(), starts_.end(), offset) -
                               starts_.begin());
  }
  size_t Column(size_t offset) const { return offset - starts_[Line(offset) - 1] + 1; }

 private:
  std::vector<size_t> starts_{0};
};

struct CsvField {
  std::string value;
  size_t at = 0;
};

// RFC 4180 records; skips blank lines and '#' comment lines between records.
class CsvReader {
 public:
  // `fatal(offset, message)` makes the error of a malformed record (an unclosed quote).
  using Fatal = std::function<Error(size_t, const std::string&)>;
  CsvReader(std::string_view text, Fatal fatal)
      : t_(text), p_(SkipBom(text)), fatal_(std::move(fatal)) {}

  // The next record in `fields`, starting at `at`; false at the end of the text.
  Result<bool> Next(std::vector<CsvField>& fields, size_t& at) {
    if (!SkipIgnoredLines()) return false;
    at = p_;
    fields.clear();
    for (;;) {
      auto field = ReadField();
      if (!field) return field.error();
      fields.push_back(std::move(*field));
      if (p_ < t_.size() && t_[p_] == ',') {
        ++p_;
        continue;
      }
      SkipLineEnd();
      return true;
    }
  }

 private:
  bool AtLineEnd() const { return p_ == t_.size() || IsLineEnd(t_[p_]); }
  void SkipLineEnd() {
    if (p_ < t_.size() && t_[p_] == '\r') ++p_;
    if (p_ < t_.size() && t_[p_] == '\n') ++p_;
  }
  void SkipBlanks() {
    while (p_ < t_.size() && IsBlank(t_[p_])) ++p_;
  }
  bool SkipIgnoredLines() {
    for (;;) {
      size_t q = p_;
      while (q < t_.size() && IsBlank(t_[q])) ++q;
      if (q == t_.size()) return false;
      if (!IsLineEnd(t_[q]) && t_[q] != '#') return true;
      p_ = q;
      while (!AtLineEnd()) ++p_;
      SkipLineEnd();
    }
  }
  Result<CsvField> ReadField() {
    SkipBlanks();
    CsvField field{"", p_};
    if (p_ == t_.size() || t_[p_] != '"') {
      const size_t start = p_;
      while (!AtLineEnd() && t_[p_] != ',') ++p_;
      size_t stop = p_;
      while (stop > start && IsBlank(t_[stop - 1])) --stop;
      field.value = std::string(t_.substr(start, stop - start));
      return field;
    }
    for (++p_;; ++p_) {
      if (p_ == t_.size()) {
        return fatal_(field.at, "expected '\"' to close the quoted field, found end of file");
      }
      if (t_[p_] == '"' && (p_ + 1 == t_.size() || t_[p_ + 1] != '"')) break;
      if (t_[p_] == '"') ++p_;  // "" is one quote
      field.value += t_[p_];
    }
    ++p_;
    SkipBlanks();
    if (!AtLineEnd() && t_[p_] != ',') {
      return fatal_(p_, "expected ',' or end of line after a quoted field, found " +
                            Describe(t_.substr(p_, 1)));
    }
    return field;
  }

  std::string_view t_;
  size_t p_;
  Fatal fatal_;
};

}  // namespace mogra::csv
