#include "core/json_nesting.h"

#include <algorithm>
#include <cstdint>

namespace mogra {

size_t FindJsonNestingBeyond(std::string_view text, size_t max_depth) {
  size_t depth = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    switch (text[i]) {
      case '"':  // skip the string, escapes included; an unterminated one ends the text
        for (++i; i < text.size() && text[i] != '"'; ++i) i += text[i] == '\\';
        break;
      case '[':
      case '{':
        if (++depth > max_depth) return i;
        break;
      case ']':
      case '}':
        depth -= depth > 0;
        break;
      default:
        break;
    }
  }
  return std::string_view::npos;
}

Status CheckJsonNesting(std::string_view text, std::string_view where, size_t max_depth) {
  const size_t at = FindJsonNestingBeyond(text, max_depth);
  if (at == std::string_view::npos) return Status::Ok();
  const std::string limit = std::to_string(max_depth);
  return MakeError(
      ErrorCode::kInvalidInput,
      std::string(where) + ":" + TextLineColumn(text, at) + ": JSON nested deeper than " + limit +
          " levels of arrays and objects (expected at most " + limit + ", found more)");
}

std::string TextLineColumn(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  uint32_t line = 1, column = 1;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xc0) != 0x80) {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

}  // namespace mogra
