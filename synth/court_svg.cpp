#include "synth/court_svg.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <span>
#include <string_view>

#include <glm/geometric.hpp>

#include "core/file_io.h"
#include "core/xml_text.h"
#include "synth/court_dimensions.h"
#include "synth/court_svg_internal.h"
#include "synth/player_colours.h"

namespace mogra {
namespace court_svg {

Frame ChooseFrame(const CourtPlot& plot) {
  double balance = 0.0;
  const auto add = [&](glm::vec2 p) {
    if (Finite(p)) balance += p.y - plot.rim.y;
  };
  for (const CourtPlayerPath& player : plot.players)
    std::for_each(player.path.begin(), player.path.end(), add);
  for (const CourtMark& mark : plot.diagram)
    std::for_each(mark.points.begin(), mark.points.end(), add);
  for (const CourtArc& arc : plot.arcs) {
    add(arc.from);
    add(arc.to);
  }
  return {plot.rim, balance < 0.0 ? -1.0f : 1.0f};
}

}  // namespace court_svg

namespace {

using court_svg::ChooseFrame;
using court_svg::Finite;
using court_svg::Frame;
using court_svg::kCircleRadius;

// FIBA half court, metres (court_dimensions.h).
using namespace court;

// Drawing, metres (SVG user units).
constexpr float kMargin = 0.8f;
constexpr float kTitleHeight = 0.9f;
constexpr float kLegendHeight = 1.7f;
constexpr float kPixelsPerMetre = 40.0f;
constexpr float kArrowLength = 0.32f;
constexpr float kArrowHalfWidth = 0.13f;
constexpr float kZigzagAmplitude = 0.16f;
constexpr float kZigzagStep = 0.22f;
constexpr float kScreenHalfBar = 0.32f;
constexpr float kArcLift = 0.22f;  // control point offset / flight length

constexpr std::string_view kMarkColour = "#333333";
constexpr std::string_view kPassArcColour = "#ff7f0e";
constexpr std::string_view kShotArcColour = "#a63603";

// Millimetre precision, no trailing zeros, never "-0".
std::string Num(float value) {
  std::array<char, 32> buffer;
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(),
                                          static_cast<double>(value), std::chars_format::fixed, 3);
  if (error != std::errc()) return "0";
  std::string text(buffer.data(), end);
  while (!text.empty() && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  if (text == "-0" || text.empty()) text = "0";
  return text;
}

std::vector<glm::vec2> Mapped(const Frame& frame, std::span<const glm::vec2> points) {
  std::vector<glm::vec2> out;
  out.reserve(points.size());
  for (const glm::vec2& p : points) {
    if (Finite(p)) out.push_back(frame(p));
  }
  return out;
}

std::string PointList(std::span<const glm::vec2> points) {
  std::string out;
  for (const glm::vec2& p : points) {
    if (!out.empty()) out += ' ';
    out += Num(p.x) + "," + Num(p.y);
  }
  return out;
}

void Polyline(std::string& out, std::span<const glm::vec2> points, std::string_view attributes) {
  out += "<polyline points=\"" + PointList(points) + "\" " + std::string(attributes) + "/>\n";
}

void Line(std::string& out, glm::vec2 a, glm::vec2 b, std::string_view attributes) {
  out += "<line x1=\"" + Num(a.x) + "\" y1=\"" + Num(a.y) + "\" x2=\"" + Num(b.x) + "\" y2=\"" +
         Num(b.y) + "\" " + std::string(attributes) + "/>\n";
}

void Circle(std::string& out, glm::vec2 c, float r, std::string_view attributes) {
  out += "<circle cx=\"" + Num(c.x) + "\" cy=\"" + Num(c.y) + "\" r=\"" + Num(r) + "\" " +
         std::string(attributes) + "/>\n";
}

void Text(std::string& out, glm::vec2 at, float size, std::string_view text,
          std::string_view attributes) {
  out += "<text x=\"" + Num(at.x) + "\" y=\"" + Num(at.y) + "\" font-size=\"" + Num(size) + "\" " +
         std::string(attributes) + ">" + XmlEscaped(text) + "</text>\n";
}

// A filled triangle with its tip at `tip`, pointing away from `from`.
void Arrowhead(std::string& out, glm::vec2 from, glm::vec2 tip, std::string_view colour) {
  const glm::vec2 d = tip - from;
  const float length = glm::length(d);
  if (!(length > 1e-6f)) return;
  const glm::vec2 u = d / length, n(-u.y, u.x);
  const glm::vec2 base = tip - kArrowLength * u;
  const std::array<glm::vec2, 3> corners = {tip, base + kArrowHalfWidth * n,
                                            base - kArrowHalfWidth * n};
  out += "<polygon points=\"" + PointList(corners) + "\" fill=\"" + std::string(colour) +
         "\" stroke=\"none\"/>\n";
}

// Moves the first point `start_cut` along the first segment and the last point `end_cut` back
// along the last, where the segments are long enough (so arrows stop at the players' circles).
std::vector<glm::vec2> Trimmed(std::vector<glm::vec2> points, float start_cut, float end_cut) {
  const size_t n = points.size();
  if (n < 2) return points;
  const auto cut = [](glm::vec2& moved, glm::vec2 other, float by) {
    const glm::vec2 d = other - moved;
    const float length = glm::length(d);
    if (length > 2.0f * by + 0.1f) moved += (by / length) * d;
  };
  cut(points[0], points[1], start_cut);
  cut(points[n - 1], points[n - 2], end_cut);
  return points;
}

std::vector<glm::vec2> Zigzag(std::span<const glm::vec2> points) {
  std::vector<glm::vec2> out;
  if (points.empty()) return out;
  out.push_back(points[0]);
  int side = 1;
  for (size_t i = 1; i < points.size(); ++i) {
    const glm::vec2 a = points[i - 1], b = points[i];
    const float length = glm::length(b - a);
    if (!(length > 1e-6f)) continue;
    const glm::vec2 u = (b - a) / length, n(-u.y, u.x);
    const int steps = std::max(2, static_cast<int>(std::lround(length / kZigzagStep)));
    for (int k = 1; k < steps; ++k) {
      out.push_back(a + (length * k / steps) * u + (side * kZigzagAmplitude) * n);
      side = -side;
    }
    out.push_back(b);
  }
  return out;
}

std::string TeamHex(std::string_view team) {
  return HexColour(TeamColour(team));
}

std::string MarkTeam(const CourtPlot& plot, const CourtMark& mark) {
  for (const CourtPlayerPath& player : plot.players) {
    if (player.id == mark.player) return player.team;
  }
  return "offense";
}

const char* KindName(CourtMark::Kind kind) {
  switch (kind) {
    case CourtMark::Kind::kCircle:
      return "circle";
    case CourtMark::Kind::kPath:
      return "path";
    case CourtMark::Kind::kPass:
      return "pass";
    case CourtMark::Kind::kShoot:
      return "shoot";
    case CourtMark::Kind::kScreen:
      return "screen";
    case CourtMark::Kind::kFeint:
      return "feint";
  }
  return "mark";
}

glm::vec2 ArcControl(glm::vec2 a, glm::vec2 b) {
  const glm::vec2 d = b - a;
  return 0.5f * (a + b) + kArcLift * glm::vec2(d.y, -d.x);
}

// Points along an arc of the circle (centre c, radius r) from angle a0 to a1 (radians).
std::vector<glm::vec2> ArcPoints(glm::vec2 c, float r, float a0, float a1, int steps = 48) {
  std::vector<glm::vec2> out;
  for (int k = 0; k <= steps; ++k) {
    const float a = a0 + (a1 - a0) * static_cast<float>(k) / static_cast<float>(steps);
    out.push_back(c + r * glm::vec2(std::cos(a), std::sin(a)));
  }
  return out;
}

void DrawCourt(std::string& out) {
  constexpr float kPi = std::numbers::pi_v<float>;
  const float baseline = -kRimFromBaseline, midline = kDepth - kRimFromBaseline;
  const std::string_view lines = R"(stroke="#8a6d4b" stroke-width="0.05")";
  out += "<g id=\"court\" fill=\"none\">\n";
  out += "<rect x=\"" + Num(-kHalfWidth) + "\" y=\"" + Num(baseline) + "\" width=\"" +
         Num(2 * kHalfWidth) + "\" height=\"" + Num(kDepth) + "\" fill=\"#f4e3c6\" " +
         std::string(lines) + "/>\n";
  out += "<rect x=\"" + Num(-kKeyHalfWidth) + "\" y=\"" + Num(baseline) + "\" width=\"" +
         Num(2 * kKeyHalfWidth) + "\" height=\"" + Num(kKeyDepth) + "\" fill=\"#ead2ad\" " +
         std::string(lines) + "/>\n";
  Circle(out, {0.0f, baseline + kKeyDepth}, kFreeThrowRadius, lines);
  const float corner = std::sqrt(kThreeRadius * kThreeRadius - kThreeSide * kThreeSide);
  const float side_angle = std::atan2(corner, kThreeSide);
  std::vector<glm::vec2> three = {{kThreeSide, baseline}};
  const std::vector<glm::vec2> arc = ArcPoints({0, 0}, kThreeRadius, side_angle, kPi - side_angle);
  three.insert(three.end(), arc.begin(), arc.end());
  three.push_back({-kThreeSide, baseline});
  Polyline(out, three, lines);
  Polyline(out, ArcPoints({0, 0}, kRestrictedRadius, 0.0f, kPi), lines);
  Polyline(out, ArcPoints({0, midline}, kCentreRadius, kPi, 2 * kPi), lines);
  Line(out, {-kBackboardHalfWidth, baseline + kBackboardFromBaseline},
       {kBackboardHalfWidth, baseline + kBackboardFromBaseline},
       R"(stroke="#555" stroke-width="0.06")");
  Circle(out, {0, 0}, kRimRadius, R"(stroke="#e6550d" stroke-width="0.05")");
  out += "</g>\n";
}

void DrawMark(std::string& out, const CourtPlot& plot, const Frame& frame, const CourtMark& mark) {
  const std::vector<glm::vec2> p = Mapped(frame, mark.points);
  out += "<g class=\"mark mark-" + std::string(KindName(mark.kind)) + "\" data-player=\"" +
         XmlEscaped(mark.player) + "\">\n";
  const std::string stroke = "stroke=\"" + std::string(kMarkColour) + "\" stroke-width=\"0.05\"";
  switch (mark.kind) {
    case CourtMark::Kind::kCircle: {
      if (p.empty()) break;
      const std::string colour = TeamHex(MarkTeam(plot, mark));
      Circle(out, p[0], kCircleRadius,
             "fill=\"#ffffff\" fill-opacity=\"0.75\" stroke=\"" + std::string(colour) +
                 "\" stroke-width=\"0.06\"");
      Text(out, p[0] + glm::vec2(0.0f, 0.1f), 0.28f, mark.player,
           "text-anchor=\"middle\" font-family=\"sans-serif\" font-weight=\"bold\" fill=\"" +
               std::string(colour) + "\"");
      break;
    }
    case CourtMark::Kind::kPass: {
      if (p.size() < 2) break;
      const std::vector<glm::vec2> t = Trimmed({p[0], p[1]}, kCircleRadius, kCircleRadius);
      Line(out, t[0], t[1], stroke + " stroke-dasharray=\"0.18 0.12\"");
      Arrowhead(out, t[0], t[1], kMarkColour);
      break;
    }
    case CourtMark::Kind::kShoot: {
      if (p.size() < 2) break;
      const std::vector<glm::vec2> t = Trimmed({p[0], p[1]}, kCircleRadius, kRimRadius);
      Line(out, t[0], t[1], "stroke=\"" + std::string(kMarkColour) + "\" stroke-width=\"0.09\"");
      Arrowhead(out, t[0], t[1], kMarkColour);
      break;
    }
    case CourtMark::Kind::kPath:
    case CourtMark::Kind::kFeint:
    case CourtMark::Kind::kScreen: {
      if (p.size() < 2) {
        if (!p.empty()) Circle(out, p[0], 0.08f, "fill=\"" + std::string(kMarkColour) + "\"");
        break;
      }
      // Leave the player's circle when the move starts at one (a later move starts where the
      // previous one ended, with no circle to clear).
      bool at_circle = false;
      for (const CourtMark& other : plot.diagram) {
        if (other.kind == CourtMark::Kind::kCircle && !other.points.empty() &&
            Finite(other.points[0]) && glm::length(frame(other.points[0]) - p[0]) < 0.05f) {
          at_circle = true;
        }
      }
      const std::vector<glm::vec2> t = Trimmed(p, at_circle ? kCircleRadius : 0.0f, 0.0f);
      const std::vector<glm::vec2> line = mark.kind == CourtMark::Kind::kFeint ? Zigzag(t) : t;
      Polyline(out, line, stroke);
      const glm::vec2 end = line.back(), before = line[line.size() - 2];
      if (mark.kind == CourtMark::Kind::kScreen) {
        const glm::vec2 d = end - before;
        const float length = glm::length(d);
        if (length > 1e-6f) {
          const glm::vec2 n = glm::vec2(-d.y, d.x) / length;
          Line(out, end - kScreenHalfBar * n, end + kScreenHalfBar * n,
               "stroke=\"" + std::string(kMarkColour) + "\" stroke-width=\"0.08\"");
        }
      } else {
        Arrowhead(out, before, end, kMarkColour);
      }
      break;
    }
  }
  out += "</g>\n";
}

void DrawPlayer(std::string& out, const Frame& frame, const CourtPlayerPath& player,
                size_t player_index, std::string_view colour,
                const std::vector<CourtLabel>& labels) {
  out += "<g class=\"player\" data-player=\"" + XmlEscaped(player.id) + "\" data-team=\"" +
         XmlEscaped(player.team) + "\">\n";
  const std::vector<glm::vec2> path = Mapped(frame, player.path);
  if (path.size() >= 2) {
    Polyline(out, path, "stroke=\"" + std::string(colour) + "\" stroke-width=\"0.07\"");
    Arrowhead(out, path[path.size() - 2], path.back(), colour);
  }
  if (!path.empty()) Circle(out, path.front(), 0.09f, "fill=\"" + std::string(colour) + "\"");
  for (const auto& [index, symbol] : player.labels) {
    if (index >= player.path.size() || !Finite(player.path[index])) continue;
    Circle(out, frame(player.path[index]), court_svg::kAnchorDotRadius,
           "fill=\"#ffffff\" stroke=\"" + std::string(colour) + "\" stroke-width=\"0.03\"");
  }
  // The labels, where LayoutCourtLabels put them, each with its box for tools and tests.
  for (const CourtLabel& label : labels) {
    if (label.player_index != player_index) continue;
    if (label.leader) {
      const glm::vec2 end = glm::clamp(label.anchor, label.lo, label.hi);
      Line(out, label.anchor, end,
           "stroke=\"" + std::string(colour) + "\" stroke-width=\"0.02\" stroke-opacity=\"0.7\"");
    }
    const float ascent = label.size * 0.76f;
    out += "<text class=\"label\" data-box=\"" + Num(label.lo.x) + " " + Num(label.lo.y) + " " +
           Num(label.hi.x) + " " + Num(label.hi.y) + "\" x=\"" + Num(label.lo.x) + "\" y=\"" +
           Num(label.lo.y + ascent) + "\" font-size=\"" + Num(label.size) +
           "\" font-family=\"sans-serif\"" + (label.bold ? " font-weight=\"bold\"" : "") +
           " fill=\"" + std::string(colour) + "\">" + XmlEscaped(label.text) + "</text>\n";
  }
  out += "</g>\n";
}

void DrawArc(std::string& out, const Frame& frame, const CourtArc& arc) {
  if (!Finite(arc.from) || !Finite(arc.to)) return;
  const glm::vec2 a = frame(arc.from), b = frame(arc.to), c = ArcControl(a, b);
  const std::string_view colour = arc.shot ? kShotArcColour : kPassArcColour;
  out += "<path class=\"arc arc-" + std::string(arc.shot ? "shot" : "pass") + "\" d=\"M " +
         Num(a.x) + " " + Num(a.y) + " Q " + Num(c.x) + " " + Num(c.y) + " " + Num(b.x) + " " +
         Num(b.y) + "\" stroke=\"" + std::string(colour) +
         "\" stroke-width=\"0.07\" stroke-dasharray=\"0.01 0.14\"/>\n";
  Circle(out, b, 0.1f, "fill=\"" + std::string(colour) + "\"");
}

void DrawLegend(std::string& out, glm::vec2 at) {
  const std::string font = "font-family=\"sans-serif\" fill=\"#333333\"";
  out += "<g id=\"legend\" fill=\"none\" stroke-linecap=\"round\">\n";
  glm::vec2 row = at;
  out += "<g opacity=\"0.6\">\n";
  Circle(out, row + glm::vec2(0.3f, 0.0f), 0.2f,
         "fill=\"#ffffff\" stroke=\"" + TeamHex("offense") + "\" stroke-width=\"0.05\"");
  Circle(out, row + glm::vec2(0.8f, 0.0f), 0.2f,
         "fill=\"#ffffff\" stroke=\"" + TeamHex("defense") + "\" stroke-width=\"0.05\"");
  Line(out, row + glm::vec2(1.2f, 0.0f), row + glm::vec2(2.4f, 0.0f),
       "stroke=\"" + std::string(kMarkColour) +
           "\" stroke-width=\"0.05\" stroke-dasharray=\"0.18 0.12\"");
  out += "</g>\n";
  Text(out, row + glm::vec2(2.7f, 0.1f), 0.3f,
       "diagram: offence / defence, pass (dashed), move, shot, screen, feint", font);
  row.y += 0.7f;
  Line(out, row + glm::vec2(0.1f, 0.0f), row + glm::vec2(1.1f, 0.0f),
       "stroke=\"" + TeamHex("offense") + "\" stroke-width=\"0.07\"");
  Line(out, row + glm::vec2(1.3f, 0.0f), row + glm::vec2(2.4f, 0.0f),
       "stroke=\"" + std::string(kPassArcColour) +
           "\" stroke-width=\"0.07\" stroke-dasharray=\"0.01 0.14\"");
  Text(out, row + glm::vec2(2.7f, 0.1f), 0.3f,
       "synthesis: root path with actions, ball flight (pass / shot)", font);
  out += "</g>\n";
}

}  // namespace

std::string CourtSvg(const CourtPlot& plot) {
  const Frame frame = ChooseFrame(plot);
  const std::vector<CourtLabel> labels = LayoutCourtLabels(plot);

  // The court and every point given, in SVG coordinates.
  glm::vec2 lo(-kHalfWidth, -kRimFromBaseline), hi(kHalfWidth, kDepth - kRimFromBaseline);
  const auto include = [&](glm::vec2 p) {
    if (!Finite(p)) return;
    lo = glm::min(lo, frame(p));
    hi = glm::max(hi, frame(p));
  };
  for (const CourtPlayerPath& player : plot.players)
    std::for_each(player.path.begin(), player.path.end(), include);
  for (const CourtMark& mark : plot.diagram)
    std::for_each(mark.points.begin(), mark.points.end(), include);
  for (const CourtArc& arc : plot.arcs) {
    include(arc.from);
    include(arc.to);
    if (Finite(arc.from) && Finite(arc.to)) {
      const glm::vec2 c = ArcControl(frame(arc.from), frame(arc.to));  // bounds the curve
      lo = glm::min(lo, c);
      hi = glm::max(hi, c);
    }
  }
  for (const CourtLabel& label : labels) {
    lo = glm::min(lo, label.lo);
    hi = glm::max(hi, label.hi);
  }
  lo -= glm::vec2(kMargin, kMargin + kTitleHeight);
  hi += glm::vec2(kMargin, kMargin + kLegendHeight);
  const glm::vec2 size = hi - lo;

  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" viewBox=\"" + Num(lo.x) + " " +
         Num(lo.y) + " " + Num(size.x) + " " + Num(size.y) + "\" width=\"" +
         Num(std::round(size.x * kPixelsPerMetre)) + "\" height=\"" +
         Num(std::round(size.y * kPixelsPerMetre)) + "\">\n";
  out += "<title>" + XmlEscaped(plot.title) + "</title>\n";
  out += "<rect x=\"" + Num(lo.x) + "\" y=\"" + Num(lo.y) + "\" width=\"" + Num(size.x) +
         "\" height=\"" + Num(size.y) + "\" fill=\"#ffffff\"/>\n";
  Text(out, {lo.x + kMargin, lo.y + kMargin + 0.2f}, 0.5f, plot.title,
       "font-family=\"sans-serif\" font-weight=\"bold\" fill=\"#222222\"");
  DrawCourt(out);

  out +=
      "<g id=\"diagram\" opacity=\"0.6\" fill=\"none\" stroke-linecap=\"round\" "
      "stroke-linejoin=\"round\">\n";
  for (const CourtMark& mark : plot.diagram) DrawMark(out, plot, frame, mark);
  out += "</g>\n";

  out += "<g id=\"synthesis\" fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  uint32_t offence = 0, defence = 0;
  for (size_t p = 0; p < plot.players.size(); ++p) {
    const CourtPlayerPath& player = plot.players[p];
    const std::string colour =
        HexColour(PlayerColour(player.team, player.team == "defense" ? defence++ : offence++));
    DrawPlayer(out, frame, player, p, colour, labels);
  }
  for (const CourtArc& arc : plot.arcs) DrawArc(out, frame, arc);
  out += "</g>\n";

  DrawLegend(out, {lo.x + kMargin, hi.y - kLegendHeight + 0.2f});
  out += "</svg>\n";
  return out;
}

Status WriteCourtSvg(const std::string& path, const CourtPlot& plot) {
  return WriteFileAtomically(path, CourtSvg(plot));
}

}  // namespace mogra
