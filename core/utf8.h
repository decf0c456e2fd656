// UTF-8 well-formedness, for writers whose output must be valid UTF-8 (nlohmann::json refuses to
// serialise anything else, XML forbids it) while names read from files are often Latin-1.
// Checks the lead byte's length and the continuation bytes; overlong forms and surrogates pass.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace mogra {

inline constexpr std::string_view kReplacementCharacter = "\xEF\xBF\xBD";  // U+FFFD

// The byte length (1 to 4) of the UTF-8 sequence starting at text[i], or 0 when the bytes there
// are not one (a stray continuation byte, a bad lead, a sequence cut short).
inline size_t Utf8SequenceLength(std::string_view text, size_t i) {
  const auto lead = static_cast<unsigned char>(text[i]);
  const size_t length = lead < 0x80           ? 1
                        : (lead >> 5) == 0x6  ? 2
                        : (lead >> 4) == 0xE  ? 3
                        : (lead >> 3) == 0x1E ? 4
                                              : 0;
  bool valid = length > 0 && i + length <= text.size();
  for (size_t k = 1; valid && k < length; ++k) {
    valid = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
  }
  return valid ? length : 0;
}

// Appends the sequence at text[i] to `out` and steps `i` past it; a byte that starts no valid
// sequence becomes U+FFFD and is stepped over alone.
inline void AppendUtf8Sequence(std::string_view text, size_t& i, std::string& out) {
  if (const size_t length = Utf8SequenceLength(text, i)) {
    out.append(text.substr(i, length));
    i += length;
  } else {
    out += kReplacementCharacter;
    ++i;
  }
}

// `text` with every byte that starts no valid sequence replaced by U+FFFD.
inline std::string ValidUtf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  size_t i = 0;
  while (i < text.size()) AppendUtf8Sequence(text, i, out);
  return out;
}

}  // namespace mogra
