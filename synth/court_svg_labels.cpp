// court.svg's label layout: greedy placement around each anchor, nearest free spot first.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "synth/court_svg_internal.h"

namespace mogra {
namespace {

using court_svg::Finite;

constexpr float kAscent = 0.76f;   // of the font size, above the baseline
constexpr float kDescent = 0.24f;  // below it
constexpr float kPadding = 0.04f;  // clear space kept around every box, metres
// Rings around the anchor: the gap between the anchor and the box, metres. A label beyond the
// first ring gets a leader line.
constexpr std::array<float, 9> kRings = {0.08f, 0.3f, 0.55f, 0.85f, 1.2f, 1.6f, 2.1f, 2.7f, 3.4f};
constexpr int kDirections = 12;
// Consecutive actions of one symbol this close to the first of them share one label, metres.
constexpr float kSameSpot = 0.5f;

struct Box {
  glm::vec2 lo, hi;
  bool Meets(const Box& other) const {
    return lo.x < other.hi.x + kPadding && other.lo.x < hi.x + kPadding &&
           lo.y < other.hi.y + kPadding && other.lo.y < hi.y + kPadding;
  }
  float Overlap(const Box& other) const {
    const glm::vec2 a = glm::max(lo, other.lo) - kPadding, b = glm::min(hi, other.hi) + kPadding;
    return std::max(0.0f, b.x - a.x) * std::max(0.0f, b.y - a.y);
  }
};

Box Around(glm::vec2 centre, float radius) {
  return {centre - radius, centre + radius};
}

// Advance widths in em, close to DejaVu Sans (what Chromium and rsvg use for sans-serif on
// Debian) and a little above Helvetica/Arial, so the estimate errs wide.
float Advance(unsigned char c) {
  if (c == ' ' || c == 'i' || c == 'l' || c == 'j' || c == '.' || c == ',' || c == ':' ||
      c == ';' || c == '!' || c == '|' || c == '\'') {
    return 0.32f;
  }
  if (c == 'f' || c == 't' || c == 'r' || c == '-' || c == '(' || c == ')' || c == '/')
    return 0.43f;
  if (c == 'm' || c == 'w') return 0.92f;
  if (c == 'M' || c == 'W') return 1.0f;
  if (c >= 'A' && c <= 'Z') return 0.74f;
  if (c >= '0' && c <= '9') return 0.64f;
  if (c == '_') return 0.52f;
  if (c >= 0x80) return 0.36f;  // a UTF-8 byte: a character is 2-4 of them, ~0.7-1 em
  return 0.64f;
}

struct Pending {
  size_t player = 0;
  glm::vec2 anchor{0.0f};
  std::string text;
  float size = 0.0f;
  bool bold = false;
};

}  // namespace

glm::vec2 EstimateTextBox(std::string_view text, float size, bool bold) {
  float em = 0.0f;
  for (const char c : text) em += Advance(static_cast<unsigned char>(c));
  return {em * size * (bold ? 1.08f : 1.0f), (kAscent + kDescent) * size};
}

std::vector<CourtLabel> LayoutCourtLabels(const CourtPlot& plot) {
  const court_svg::Frame frame = court_svg::ChooseFrame(plot);
  // What labels must leave visible: the diagram's circles (with their ids) and every anchor dot.
  std::vector<Box> taken;
  for (const CourtMark& mark : plot.diagram) {
    if (mark.kind == CourtMark::Kind::kCircle && !mark.points.empty() && Finite(mark.points[0])) {
      taken.push_back(Around(frame(mark.points[0]), court_svg::kCircleRadius));
    }
  }
  std::vector<Pending> pending;
  for (size_t p = 0; p < plot.players.size(); ++p) {  // ids first: they matter most
    const CourtPlayerPath& player = plot.players[p];
    auto last = std::find_if(player.path.rbegin(), player.path.rend(), Finite);
    if (last != player.path.rend())
      pending.push_back({p, frame(*last), player.id, court_svg::kIdLabelSize, true});
  }
  for (size_t p = 0; p < plot.players.size(); ++p) {
    const CourtPlayerPath& player = plot.players[p];
    size_t run = 0;  // how many actions the last label stands for
    std::string symbol_of_run;
    for (const auto& [index, symbol] : player.labels) {
      if (index >= player.path.size() || !Finite(player.path[index])) continue;
      const glm::vec2 at = frame(player.path[index]);
      taken.push_back(Around(at, court_svg::kAnchorDotRadius));
      // A player idling in place for twelve actions reads better as "idle ×12" than as twelve
      // labels fanned out around one spot.
      if (run > 0 && symbol == symbol_of_run && pending.back().player == p &&
          glm::length(at - pending.back().anchor) < kSameSpot) {
        pending.back().text = symbol + " \u00d7" + std::to_string(++run);
        continue;
      }
      pending.push_back({p, at, symbol, court_svg::kActionLabelSize, false});
      run = 1;
      symbol_of_run = symbol;
    }
  }

  std::vector<CourtLabel> placed;
  placed.reserve(pending.size());
  for (const Pending& label : pending) {
    const glm::vec2 extent = EstimateTextBox(label.text, label.size, label.bold);
    Box best{};
    float best_overlap = std::numeric_limits<float>::infinity();
    bool best_leader = false, found = false;
    for (size_t ring = 0; ring < kRings.size() && !found; ++ring) {
      for (int k = 0; k < kDirections && !found; ++k) {
        // Right and below first (the reading position), then round the clock both ways.
        const int step = (k + 1) / 2 * (k % 2 ? 1 : -1);
        const float angle = std::numbers::pi_v<float> / 6.0f * (1.0f + static_cast<float>(step));
        const glm::vec2 dir(std::cos(angle), std::sin(angle));
        // The box centre such that the box's near edge is `gap` from the anchor along dir.
        const float reach = 0.5f * (std::abs(dir.x) * extent.x + std::abs(dir.y) * extent.y);
        const glm::vec2 centre = label.anchor + (kRings[ring] + reach) * dir;
        const Box box{centre - 0.5f * extent, centre + 0.5f * extent};
        float overlap = 0.0f;
        for (const Box& other : taken) {
          if (box.Meets(other)) overlap += other.Overlap(box) + 1e-4f;
        }
        if (overlap < best_overlap) {
          best_overlap = overlap;
          best = box;
          best_leader = ring > 0;
          found = overlap == 0.0f;
        }
      }
    }
    taken.push_back(best);
    CourtLabel out;
    out.text = label.text;
    out.player = plot.players[label.player].id;
    out.player_index = label.player;
    out.anchor = label.anchor;
    out.lo = best.lo;
    out.hi = best.hi;
    out.size = label.size;
    out.bold = label.bold;
    out.leader = best_leader;
    placed.push_back(std::move(out));
  }
  return placed;
}

}  // namespace mogra
