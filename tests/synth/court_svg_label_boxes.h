// The label boxes a court.svg reports: data-box="lo.x lo.y hi.x hi.y" on every
// <text class="label">, for tests that check the layout from the written file.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace mogra::test {

struct SvgLabelBox {
  std::string text;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool Intersects(const SvgLabelBox& b) const {
    return x0 < b.x1 && b.x0 < x1 && y0 < b.y1 && b.y0 < y1;
  }
};

inline std::vector<SvgLabelBox> SvgLabelBoxes(const std::string& svg) {
  std::vector<SvgLabelBox> boxes;
  const std::string tag = "<text class=\"label\"";
  for (size_t at = svg.find(tag); at != std::string::npos; at = svg.find(tag, at + 1)) {
    SvgLabelBox box;
    const size_t data = svg.find("data-box=\"", at) + 10;
    std::istringstream(svg.substr(data, 80)) >> box.x0 >> box.y0 >> box.x1 >> box.y1;
    const size_t open = svg.find('>', at) + 1;
    box.text = svg.substr(open, svg.find("</text>", open) - open);
    boxes.push_back(box);
  }
  return boxes;
}

}  // namespace mogra::test
