// Text for XML and SVG documents: one escape for element text and attribute values (court.svg,
// the synthesis bench's plots).
#pragma once

#include <string>
#include <string_view>

#include "core/utf8.h"

namespace mogra {

// `text` escaped for both element text and attribute values (& < > " '); invalid UTF-8 and the
// control characters XML 1.0 forbids (all below U+0020 but tab, LF and CR) become U+FFFD.
inline std::string XmlEscaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  size_t i = 0;
  while (i < text.size()) {
    const auto lead = static_cast<unsigned char>(text[i]);
    if (lead < 0x80) {
      switch (lead) {
        case '<':
          out += "&lt;";
          break;
        case '>':
          out += "&gt;";
          break;
        case '&':
          out += "&amp;";
          break;
        case '"':
          out += "&quot;";
          break;
        case '\'':
          out += "&apos;";
          break;
        default:
          if (lead < 0x20 && lead != '\t' && lead != '\n' && lead != '\r') {
            out += kReplacementCharacter;
          } else {
            out += static_cast<char>(lead);
          }
      }
      ++i;
      continue;
    }
    AppendUtf8Sequence(text, i, out);
  }
  return out;
}

}  // namespace mogra
