// The half court every picture draws (court.svg, the contact sheet and, through
// GET /api/board/info, the tactics board): FIBA lines in metres, measured from the rim's centre
// on the ground (x across, y towards half court) or from the baseline where the name says so.
// The one home of these numbers.
#pragma once

namespace mogra {
namespace court {

inline constexpr float kHalfWidth = 7.5f;  // sideline to the middle
inline constexpr float kDepth = 14.0f;     // baseline to the half-court line
inline constexpr float kRimFromBaseline = 1.575f;
inline constexpr float kKeyHalfWidth = 2.45f;
inline constexpr float kKeyDepth = 5.8f;  // baseline to the free-throw line
inline constexpr float kThreeRadius = 6.75f;
inline constexpr float kThreeSide = 6.6f;  // the straight parts, 0.9 m inside the sidelines
inline constexpr float kFreeThrowRadius = 1.8f;
inline constexpr float kRestrictedRadius = 1.25f;
inline constexpr float kRimRadius = 0.225f;
inline constexpr float kBackboardFromBaseline = 1.2f;
inline constexpr float kBackboardHalfWidth = 0.9f;
inline constexpr float kCentreRadius = 1.8f;

}  // namespace court

// The same numbers as one value, for what lists them (the board's court JSON).
struct FibaHalfCourt {
  float half_width = court::kHalfWidth;
  float depth = court::kDepth;
  float rim_from_baseline = court::kRimFromBaseline;
  float key_half_width = court::kKeyHalfWidth;
  float key_depth = court::kKeyDepth;
  float three_radius = court::kThreeRadius;
  float three_side = court::kThreeSide;
  float free_throw_radius = court::kFreeThrowRadius;
  float restricted_radius = court::kRestrictedRadius;
  float rim_radius = court::kRimRadius;
  float backboard_from_baseline = court::kBackboardFromBaseline;
  float backboard_half_width = court::kBackboardHalfWidth;
  float centre_radius = court::kCentreRadius;
};

}  // namespace mogra
