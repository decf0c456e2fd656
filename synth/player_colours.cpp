#include "synth/player_colours.h"

#include <array>
#include <cmath>
#include <cstdio>

namespace mogra {
namespace {

// Matplotlib's "tab10" colours, split warm (offence) and cool (defence): distinct from each other
// and from the court's wood, readable on white paper and on the floor.
constexpr std::array<Srgb8, 5> kOffence = {{{0xd6, 0x27, 0x28},
                                            {0xe6, 0x55, 0x0d},
                                            {0x8c, 0x56, 0x4b},
                                            {0xe3, 0x77, 0xc2},
                                            {0xbc, 0xbd, 0x22}}};
constexpr std::array<Srgb8, 5> kDefence = {{{0x1f, 0x77, 0xb4},
                                            {0x17, 0xbe, 0xcf},
                                            {0x94, 0x67, 0xbd},
                                            {0x2c, 0xa0, 0x2c},
                                            {0x7f, 0x7f, 0x7f}}};

float DecodeSrgb(uint8_t value) {
  const float c = static_cast<float>(value) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

}  // namespace

Srgb8 PlayerColour(std::string_view team, uint32_t rank) {
  const auto& palette = team == "defense" ? kDefence : kOffence;
  return palette[rank % palette.size()];
}

Srgb8 PlayerColour(const SynthesisProblem& problem, uint32_t c) {
  uint32_t rank = 0;
  for (uint32_t k = 0; k < c; ++k) rank += problem.characters[k].team == problem.characters[c].team;
  return PlayerColour(problem.characters[c].team, rank);
}

Srgb8 TeamColour(std::string_view team) {
  return PlayerColour(team, 0);
}

Srgb8 ShortsColour(Srgb8 jersey) {
  const auto darken = [](uint8_t v) { return static_cast<uint8_t>(v * 11 / 20); };  // 55 %
  return {darken(jersey.r), darken(jersey.g), darken(jersey.b)};
}

std::string HexColour(Srgb8 colour) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", colour.r, colour.g, colour.b);
  return text;
}

glm::vec3 DisplayColour(Srgb8 colour) {
  return glm::vec3(colour.r, colour.g, colour.b) / 255.0f;
}

glm::vec3 LinearColour(Srgb8 colour) {
  return {DecodeSrgb(colour.r), DecodeSrgb(colour.g), DecodeSrgb(colour.b)};
}

}  // namespace mogra
