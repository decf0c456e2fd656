// The players' colours: one palette per team, in the diagram's order within the team, shared by
// court.svg, the contact sheet and scene.glb (whose materials and extras the tactics board shows
// as they are). Colours are sRGB, 8 bits per channel, as a person picks them; Linear() gives
// glTF's baseColorFactor.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <glm/vec3.hpp>

#include "synth/problem.h"

namespace mogra {

struct Srgb8 {
  uint8_t r = 0, g = 0, b = 0;
};

// The jersey of the `rank`-th player (0-based, in diagram order) of `team` ("offense" or
// "defense"; anything else is offence). Five colours per team, then they repeat.
Srgb8 PlayerColour(std::string_view team, uint32_t rank);

// The jersey of character `c` of `problem`: PlayerColour of its team and its rank among the
// team's characters before it.
Srgb8 PlayerColour(const SynthesisProblem& problem, uint32_t c);

// The team's first colour: court.svg's markers and the board's team swatches.
Srgb8 TeamColour(std::string_view team);

// The shorts: the jersey darkened, so that the two read as one player's kit.
Srgb8 ShortsColour(Srgb8 jersey);

// "#d62728".
std::string HexColour(Srgb8 colour);

// Each channel / 255, still sRGB-encoded: for the software renderer, which shades in display space.
glm::vec3 DisplayColour(Srgb8 colour);

// Each channel decoded from sRGB to linear light (IEC 61966-2-1): glTF's baseColorFactor.
glm::vec3 LinearColour(Srgb8 colour);

}  // namespace mogra
