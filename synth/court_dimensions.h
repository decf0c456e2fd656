// The half court both pictures draw (court.svg and the contact sheet): FIBA lines in metres,
// measured from the rim's centre on the ground (x across, y towards half court) or from the
// baseline where the name says so.
#pragma once

namespace mogra::court {

inline constexpr float kHalfWidth = 7.5f;        // sideline to the middle
inline constexpr float kDepth = 14.0f;           // baseline to the half-court line
inline constexpr float kRimFromBaseline = 1.575f;
inline constexpr float kKeyHalfWidth = 2.45f;
inline constexpr float kKeyDepth = 5.8f;         // baseline to the free-throw line
inline constexpr float kThreeRadius = 6.75f;
inline constexpr float kThreeSide = 6.6f;        // the straight parts, 0.9 m inside the sidelines
inline constexpr float kFreeThrowRadius = 1.8f;
inline constexpr float kRestrictedRadius = 1.25f;
inline constexpr float kRimRadius = 0.225f;
inline constexpr float kBackboardFromBaseline = 1.2f;

}  // namespace mogra::court
