// Basketball tactics-board diagrams (paper §6; format: docs/diagram-format.md).
//
//   ReadDiagram / ParseDiagram   JSON → Diagram: structure and types only, with located errors
//                                ("file: /elements/2/path: expected …, found …").
//   CompileDiagram               Diagram + grammar → SynthesisProblem (synth/problem.h): each
//                                player's role string X̂, the auxiliary rules (pos at circles
//                                and path ends, dir for shots and passes, synch for pass → catch,
//                                screen → push and shot → block), the initial ball holder traced
//                                backward from the last ball action, and every feasibility check.
//                                An infeasible diagram comes back as kInvalidInput with a reason
//                                that names the element and the players.
//   RoleChecker                  whether a role X̂ is a subsequence of some string the grammar
//                                derives from a start symbol, with an example string.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "core/result.h"
#include "grammars/grammar.h"
#include "synth/problem.h"

namespace mogra {

enum class DiagramTeam : uint8_t { kOffense, kDefense };

struct DiagramPlayer {
  std::string id;  // "A1", "D2"
  DiagramTeam team = DiagramTeam::kOffense;
  glm::vec2 start{0.0f};     // the circle: (x, z) in metres
  bool has_heading = false;  // heading given in the file
  float heading = 0.0f;      // radians (the file gives degrees): 0 = +z, positive towards +x
  std::string marks;         // a defender's attacker ("" = none)
  bool ball = false;         // "ball": true — the initial holder, stated instead of inferred
};

enum class ElementType : uint8_t { kMove, kPass, kShoot, kScreen, kFeint };
enum class MoveStyle : uint8_t { kAuto, kWalk, kRun, kDribble };
enum class ShotKind : uint8_t { kAuto, kShoot, kLayup };
enum class PivotSide : uint8_t { kLeft, kRight };

struct DiagramElement {
  ElementType type = ElementType::kMove;
  uint32_t step = 0;            // time step; default: the element's 1-based position in `elements`
  std::string player;           // move, shoot, screen, feint: who; pass: the passer ("from")
  std::string receiver;         // pass: "to"
  std::string defender;         // screen: the defender screened
  std::string blocked_by;       // shoot: a defender who blocks ("" = none)
  std::vector<glm::vec2> path;  // move, screen, feint: the points after the current one
  MoveStyle style = MoveStyle::kAuto;  // move, screen
  ShotKind shot = ShotKind::kAuto;     // shoot
  PivotSide pivot = PivotSide::kLeft;  // feint by the ball holder (a rapid pivot)
};

struct Diagram {
  std::string file;  // for messages
  std::string name;
  glm::vec2 rim{0.0f};
  std::vector<DiagramPlayer> players;
  std::vector<DiagramElement> elements;
};

const char* ElementTypeName(ElementType type);
const char* TeamName(DiagramTeam team);  // "offense", "defense"

// "element 3 (pass A1 → A2)": 1-based, as in every message (JSON pointer /elements/2).
std::string DescribeElement(const Diagram& diagram, size_t index);

// Parses diagram JSON. Errors are kInvalidInput: "file:line:column: invalid JSON: …" for syntax,
// "file: /players/1/team: expected \"offense\" or \"defense\", found \"red\"" for structure.
Result<Diagram> ParseDiagram(std::string_view text, const std::string& file = "<input>");

// Reads and parses a diagram file (kNotFound / kIo when it cannot be read).
Result<Diagram> ReadDiagram(const std::string& path);

// Whether a role is realisable: a subsequence of at least one string of L(start). Built once per
// grammar (it compiles a copy of the grammar in which every terminal is optional); not
// thread-safe (it owns an Earley parser).
class RoleChecker {
 public:
  struct Check {
    bool realisable = false;
    // Not realisable: the shortest prefix of the role that is not realisable has this length
    // minus one elements; role[failed_at] is the first symbol that cannot come.
    uint32_t failed_at = 0;
    std::string message;               // not realisable: why, for people
    std::vector<std::string> example;  // realisable: a valid string containing the role (may be
                                       // empty when none is found within a few insertions)
  };

  static Result<RoleChecker> Create(const Grammar& grammar);
  RoleChecker(RoleChecker&&) noexcept;
  RoleChecker& operator=(RoleChecker&&) noexcept;
  ~RoleChecker();

  // `start`: a start symbol name ("SA"); an unknown start or symbol is not realisable.
  Check Verify(std::span<const std::string> role, const std::string& start);

 private:
  RoleChecker();
  struct State;
  std::unique_ptr<State> state_;
};

// Where an infeasible diagram is at fault, for a board that marks it: the element (0-based,
// -1 when the reason is about players only) and the players the reason names.
struct DiagramFault {
  int32_t element = -1;
  std::vector<std::string> players;
};

// Derives the synthesis problem and checks feasibility against `grammar` (basketball.mg: SA for
// offence, SD for defence). Errors (kInvalidInput) are the reasons of docs/diagram-format.md;
// `fault`, when given, receives where (reset on success).
Result<SynthesisProblem> CompileDiagram(const Diagram& diagram, const Grammar& grammar,
                                        DiagramFault* fault = nullptr);

}  // namespace mogra
