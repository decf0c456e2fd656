#include "body/joint_names.h"

#include "core/text.h"

namespace mogra {
namespace {

bool IsSeparator(char c) {
  return c == '_' || c == '.' || c == '-' || c == ' ';
}

Side SideWord(std::string_view word) {
  if (word == "left" || word == "l") return Side::kLeft;
  if (word == "right" || word == "r") return Side::kRight;
  return Side::kNone;
}

}  // namespace

std::string JointNameCore(std::string_view name) {
  const size_t colon = name.find_last_of(":|");
  if (colon != std::string_view::npos) name = name.substr(colon + 1);
  std::string core;
  core.reserve(name.size());
  for (char c : name) {
    if (!IsSeparator(c)) core += AsciiLower(c);
  }
  return core;
}

Side SideOfPart(std::string_view core, std::string_view part) {
  if (core.size() <= part.size()) return Side::kNone;
  if (core.ends_with(part)) {
    const Side side = SideWord(core.substr(0, core.size() - part.size()));
    if (side != Side::kNone) return side;
  }
  if (core.starts_with(part)) return SideWord(core.substr(part.size()));
  return Side::kNone;
}

}  // namespace mogra
