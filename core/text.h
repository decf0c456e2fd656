// ASCII case helpers shared by the parsers (BVH keywords and channel names, label-track
// headers, joint-name matching). ASCII only on purpose: file formats' keywords are ASCII, and
// locale-dependent folding would make parsing depend on the user's environment.
#pragma once

#include <string>
#include <string_view>

namespace mogra {

inline char AsciiLower(char c) {
  return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
}

inline std::string AsciiLower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = AsciiLower(c);
  return out;
}

inline bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (AsciiLower(a[i]) != AsciiLower(b[i])) return false;
  }
  return true;
}

}  // namespace mogra
