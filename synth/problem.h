// What the sampler must satisfy (issue 6): per character, the role string X̂ and auxiliary
// semantic rules on the actions of that role; between characters, synchronisations. A tactics
// diagram (synth/diagram.h) is compiled into a SynthesisProblem; tests may build one directly.
//
// Units: metres on the ground plane (x, z; y is up, as in the takes), radians for headings
// (0 = facing +z, positive towards +x), seconds for times. Plain data, owned by value.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

namespace mogra {

inline constexpr uint32_t kNoCharacter = 0xffffffffu;

// A constraint on one action of a character's role string X̂: `role_index` names the element
// of X̂ (the sampler maps it to the clip of X that the LCS matches with it).
struct ActionConstraint {
  enum class Kind : uint8_t {
    kPosition,   // f_pos: root at `point` at the clip's first (at_start) or last frame
    kDirection,  // f_dir: facing `point`, or the character `target` when set
    kDistance,   // f_dist: distance to `point` / `target` inside [near_m, far_m]
    kLine,       // f_line: root on the segment line_a → line_b (line_b = target's root when set)
  } kind = Kind::kPosition;
  uint32_t role_index = 0;
  bool at_start = false;
  glm::vec2 point{0.0f};
  uint32_t target = kNoCharacter;  // another character, instead of a fixed point
  float near_m = 0.0f, far_m = 1e9f;
  glm::vec2 line_a{0.0f}, line_b{0.0f};
  float weight = 1.0f;  // c_k
  std::string source;   // what produced it, for reports: "diagram: circle of A1", "grammar: pass"
};

// f_synch between two characters' events: t(b) - t(a) = offset, where offset is the ball's
// flight time between the two positions when `flight_time` is set (pass → catch), else
// `offset_s` (screen → push: 0).
struct SynchConstraint {
  uint32_t character_a = 0, role_index_a = 0;
  std::string event_a;  // "release"; an empty name means the clip's end
  uint32_t character_b = 0, role_index_b = 0;
  std::string event_b;  // "catch"; an empty name means the clip's start
  bool flight_time = false;
  float offset_s = 0.0f;
  float weight = 1.0f;
  std::string source;
};

struct CharacterProblem {
  std::string id;            // "A1", "D2"
  std::string team;          // "offense" or "defense"
  std::string start_symbol;  // the grammar's start symbol for the team: "SA" or "SD"
  glm::vec2 start_position{0.0f};
  float start_heading = 0.0f;
  // false: the diagram gave no heading, and the character starts facing its first positional
  // target (the end of its first path) instead of start_heading.
  bool heading_fixed = false;
  bool has_ball = false;          // the initial ball holder
  uint32_t marks = kNoCharacter;  // a defender's attacker
  std::vector<std::string> role;  // X̂: terminals in order, the diagram's role string
  std::vector<ActionConstraint> constraints;
};

struct SynthesisProblem {
  std::string name;
  glm::vec2 rim{0.0f, 0.0f};
  std::vector<CharacterProblem> characters;
  std::vector<SynchConstraint> synchs;
};

}  // namespace mogra
