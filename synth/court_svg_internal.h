// Shared by court_svg.cpp and court_svg_labels.cpp (internal to synth/).
#pragma once

#include <cmath>

#include <glm/vec2.hpp>

#include "synth/court_svg.h"

namespace mogra::court_svg {

// Diagram circles and their ids (drawn by court_svg.cpp, avoided by the labels), metres.
inline constexpr float kCircleRadius = 0.35f;
// Player id labels and action labels, font sizes in metres.
inline constexpr float kIdLabelSize = 0.3f;
inline constexpr float kActionLabelSize = 0.22f;
// The dot drawn at an action label's anchor.
inline constexpr float kAnchorDotRadius = 0.06f;

inline bool Finite(glm::vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// World (x, z) → SVG (metres, origin at the rim, a half turn when the court opens towards −z).
struct Frame {
  glm::vec2 rim{0.0f};
  float sign = 1.0f;
  glm::vec2 operator()(glm::vec2 p) const { return sign * (p - rim); }
};

Frame ChooseFrame(const CourtPlot& plot);

}  // namespace mogra::court_svg
