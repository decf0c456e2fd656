// court.svg (issue 6): a top-down plot of a half court with each player's synthesised root path,
// the synthesised pass and shot arcs, and the tactics diagram's own marks overlaid, so that a
// coach can compare the diagram with the result at a glance.
//
// Plain data in, SVG text out: nothing here knows about the sampler or the diagram compiler.
// Court coordinates are the diagram's: (x, z) in metres on the ground, with the rim at
// CourtPlot::rim.
//
// The drawing: a FIBA half court (15 m × 14 m; key 4.9 m × 5.8 m; three-point line 6.75 m; rim
// 1.575 m from the baseline) placed so that its rim is the given rim point and it opens towards
// the side of the rim where the plotted points are (+z when they are balanced). SVG user units
// are metres with the origin at the rim: svg = s · (p − rim) per axis, s = +1 when the court
// opens towards +z and −1 otherwise (a half turn, never a mirror), so +y points away from the
// baseline, down the page. The viewBox holds the whole court, every point given, a margin, the
// title above and the legend below.
//
// Layers, bottom to top: the court lines; the diagram (group id "diagram", faded and dashed
// where the board would be: red circles for offence and blue for defence with player ids, a
// dashed arrow per pass, a solid arrow to the rim per shot, an arrowed polyline per move, a
// zigzag per feint, a T-ended polyline per screen — each mark one <g class="mark mark-KIND">);
// the synthesis (group id "synthesis": per player a solid polyline in the player's colour with
// its action labels, one <g class="player" data-player="ID"> each; per ball flight a dotted
// quadratic Bézier lifted to the left of its direction, <path class="arc arc-pass|arc-shot">);
// the legend. Action and player labels are laid out so that no two overlap (LayoutCourtLabels).
// Text is escaped (ids may hold <, &, quotes); non-finite points are left out.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

#include "core/result.h"
#include "synth/court_dimensions.h"  // FibaHalfCourt

namespace mogra {

struct CourtPlayerPath {
  std::string id;
  std::string team;             // "offense" | "defense"
  std::vector<glm::vec2> path;  // synthesised root path on the ground (x, z metres), per frame
  std::vector<std::pair<size_t, std::string>> labels;  // (path index, action symbol) per action
};

struct CourtMark {
  enum class Kind { kCircle, kPath, kPass, kShoot, kScreen, kFeint };
  Kind kind = Kind::kCircle;
  // circle: the id drawn (red for offence, blue for defence: the team of the CourtPlot::players
  // entry with this id, offence when there is none); pass: the passer; others: who acts.
  std::string player;
  // circle: 1 point; path, feint, screen: a polyline from where the move starts; pass: from, to;
  // shoot: from, rim.
  std::vector<glm::vec2> points;
};

struct CourtArc {  // a synthesised ball flight
  glm::vec2 from{0.0f};
  glm::vec2 to{0.0f};
  bool shot = false;
};

struct CourtPlot {
  std::string title;
  glm::vec2 rim{0.0f};
  std::vector<CourtPlayerPath> players;
  std::vector<CourtMark> diagram;
  std::vector<CourtArc> arcs;
};

// ---- Labels ----------------------------------------------------------------------------------
//
// Each player's id (at the end of its path) and action symbols (at their path points) are placed
// greedily, ids first, then actions in order: at the first spot around the label's anchor,
// nearest first (12 directions per ring, rings out to about 2 m), where its box meets no label
// placed before it, no diagram circle or its id, and no other label's anchor dot. A label put
// farther than one ring from its anchor is joined to it by a thin leader line. When no spot is
// free (a crowd), the one overlapping least is taken. Consecutive actions of one symbol within
// 0.5 m of the first share one label ("idle ×12"). Boxes come from EstimateTextBox.

struct CourtLabel {
  std::string text;
  std::string player;            // its player's id…
  size_t player_index = 0;       // …and place in CourtPlot::players
  glm::vec2 anchor{0.0f};        // the point labelled (SVG coordinates, metres)
  glm::vec2 lo{0.0f}, hi{0.0f};  // the text's box: baseline at lo.y + ascent
  float size = 0.0f;             // font size, metres
  bool bold = false;
  bool leader = false;  // drawn with a leader line from the anchor
};

// The box of `text` in CourtSvg's sans-serif at `size` (metres) whose top-left corner is (0, 0):
// width from per-character advances (DejaVu Sans/Helvetica-like, rounded up), height ascent +
// descent. An estimate that errs on the wide side.
glm::vec2 EstimateTextBox(std::string_view text, float size, bool bold);

// Where CourtSvg draws every label (see above), in SVG coordinates.
std::vector<CourtLabel> LayoutCourtLabels(const CourtPlot& plot);

// The SVG document (UTF-8; invalid UTF-8 and XML-forbidden control characters in text are
// replaced by U+FFFD).
std::string CourtSvg(const CourtPlot& plot);

// CourtSvg, then an atomic write to `path` (temp file, fsync, rename).
Status WriteCourtSvg(const std::string& path, const CourtPlot& plot);

}  // namespace mogra
