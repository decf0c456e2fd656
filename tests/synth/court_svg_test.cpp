// court.svg (issue 6): well-formed XML, every player and mark drawn, escaping, the viewBox.
#include "synth/court_svg.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <glm/geometric.hpp>

#include "tests/support/test_support.h"
#include "tests/synth/court_svg_label_boxes.h"

namespace mogra {
namespace {

// A small well-formedness checker: one root element, balanced and properly nested tags, quoted
// attributes without '<', no duplicate attributes, '&' only as a known or numeric entity, no raw
// '<' in text. Returns "" or the first problem.
std::string CheckEntity(std::string_view text, size_t& i) {
  const size_t end = text.find(';', i);
  if (end == std::string_view::npos) return "unterminated entity at " + std::to_string(i);
  const std::string_view name = text.substr(i + 1, end - i - 1);
  const bool known =
      name == "lt" || name == "gt" || name == "amp" || name == "quot" || name == "apos";
  const bool numeric = name.size() > 1 && name[0] == '#' &&
                       name.find_first_not_of("0123456789", 1) == std::string_view::npos;
  if (!known && !numeric) return "bad entity &" + std::string(name) + "; at " + std::to_string(i);
  i = end + 1;
  return "";
}

std::string CheckXml(std::string_view text) {
  std::vector<std::string> stack;
  int roots = 0;
  size_t i = 0;
  if (text.starts_with("<?xml")) {
    i = text.find("?>");
    if (i == std::string_view::npos) return "unterminated XML declaration";
    i += 2;
  }
  const auto is_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':' ||
           c == '.';
  };
  while (i < text.size()) {
    if (text[i] == '&') {
      if (std::string e = CheckEntity(text, i); !e.empty()) return e;
      continue;
    }
    if (text[i] != '<') {
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(text[i]))) {
        return "text outside the root at " + std::to_string(i);
      }
      ++i;
      continue;
    }
    if (text.substr(i, 4) == "<!--") {
      const size_t end = text.find("-->", i);
      if (end == std::string_view::npos) return "unterminated comment";
      i = end + 3;
      continue;
    }
    const bool closing = i + 1 < text.size() && text[i + 1] == '/';
    size_t j = i + (closing ? 2 : 1);
    const size_t name_start = j;
    while (j < text.size() && is_name(text[j])) ++j;
    const std::string name(text.substr(name_start, j - name_start));
    if (name.empty()) return "a tag without a name at " + std::to_string(i);
    if (closing) {
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
      if (j >= text.size() || text[j] != '>') return "bad end tag </" + name;
      if (stack.empty() || stack.back() != name) {
        return "</" + name + "> closes <" + (stack.empty() ? "" : stack.back()) + ">";
      }
      stack.pop_back();
      i = j + 1;
      continue;
    }
    std::vector<std::string> attributes;
    bool self_closing = false;
    while (true) {
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
      if (j >= text.size()) return "unterminated tag <" + name;
      if (text[j] == '>') break;
      if (text.substr(j, 2) == "/>") {
        self_closing = true;
        ++j;
        break;
      }
      const size_t a = j;
      while (j < text.size() && is_name(text[j])) ++j;
      const std::string attribute(text.substr(a, j - a));
      if (attribute.empty() || j + 1 >= text.size() || text[j] != '=' ||
          (text[j + 1] != '"' && text[j + 1] != '\'')) {
        return "bad attribute in <" + name + "> at " + std::to_string(j);
      }
      for (const std::string& seen : attributes) {
        if (seen == attribute) return "duplicate attribute " + attribute + " in <" + name + ">";
      }
      attributes.push_back(attribute);
      const char quote = text[j + 1];
      size_t k = j + 2;
      while (k < text.size() && text[k] != quote) {
        if (text[k] == '<') return "'<' in attribute " + attribute;
        if (text[k] == '&') {
          if (std::string e = CheckEntity(text, k); !e.empty()) return e;
          continue;
        }
        ++k;
      }
      if (k >= text.size()) return "unterminated attribute " + attribute;
      j = k + 1;
    }
    if (stack.empty()) ++roots;
    if (roots > 1) return "a second root element <" + name + ">";
    if (!self_closing) stack.push_back(name);
    i = j + 1;
  }
  if (!stack.empty()) return "<" + stack.back() + "> is never closed";
  if (roots != 1) return "no root element";
  return "";
}

size_t Count(std::string_view text, std::string_view part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string_view::npos; at = text.find(part, at + 1)) {
    ++n;
  }
  return n;
}

struct ViewBox {
  float x = 0, y = 0, w = 0, h = 0;
  bool Contains(glm::vec2 p) const { return p.x > x && p.x < x + w && p.y > y && p.y < y + h; }
};

ViewBox ReadViewBox(const std::string& svg) {
  const size_t at = svg.find("viewBox=\"");
  EXPECT_NE(at, std::string::npos);
  ViewBox box;
  std::istringstream(svg.substr(at + 9)) >> box.x >> box.y >> box.w >> box.h;
  return box;
}

// A give-and-go: A1 passes to A2, cuts (a zigzag feint first) and shoots; D1 follows; A2 sets
// a screen. One mark of every kind, far-flung points, and hostile ids.
CourtPlot Sample() {
  CourtPlot plot;
  plot.title = "Give & go <test>";
  plot.rim = {0.0f, 0.0f};
  CourtPlayerPath a1{"A1", "offense", {}, {{0, "dribble"}, {20, "pass"}, {39, "shoot"}}};
  CourtPlayerPath a2{"A<2>&\"x\"", "offense", {}, {{0, "idle"}, {25, "catch"}}};
  CourtPlayerPath d1{"D1", "defense", {}, {{0, "guard"}}};
  for (int f = 0; f < 40; ++f) {
    const float s = static_cast<float>(f) / 39.0f;
    a1.path.emplace_back(-1.0f + 2.0f * s, 7.0f - 5.5f * s);
    a2.path.emplace_back(4.8f, 4.0f + 0.5f * s);
    d1.path.emplace_back(-0.5f + 2.0f * s, 6.0f - 4.5f * s);
  }
  a2.path.emplace_back(12.0f, 20.0f);  // off the court: the viewBox must follow
  plot.players = {a1, a2, d1};
  using Kind = CourtMark::Kind;
  plot.diagram = {
      {Kind::kCircle, "A1", {{-1.0f, 7.0f}}},
      {Kind::kCircle, "A<2>&\"x\"", {{4.8f, 4.0f}}},
      {Kind::kCircle, "D1", {{-0.5f, 6.0f}}},
      {Kind::kPass, "A1", {{-1.0f, 7.0f}, {4.8f, 4.0f}}},
      {Kind::kFeint, "A1", {{-1.0f, 7.0f}, {-2.0f, 6.0f}}},
      {Kind::kPath, "A1", {{-2.0f, 6.0f}, {0.0f, 3.0f}, {1.0f, 1.5f}}},
      {Kind::kShoot, "A1", {{1.0f, 1.5f}, {0.0f, 0.0f}}},
      {Kind::kScreen, "A<2>&\"x\"", {{4.8f, 4.0f}, {-9.0f, -3.0f}}},
  };
  plot.arcs = {{{-0.2f, 4.5f}, {4.8f, 4.2f}, false}, {{1.0f, 1.5f}, {0.0f, 0.0f}, true}};
  return plot;
}

TEST(CourtSvg, IsWellFormedXml) {
  const std::string svg = CourtSvg(Sample());
  EXPECT_EQ(CheckXml(svg), "");
  EXPECT_TRUE(svg.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg "));
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
}

TEST(CourtSvg, TheCheckerCatchesBrokenXml) {
  EXPECT_EQ(CheckXml("<a><b/></a>"), "");
  EXPECT_NE(CheckXml("<a><b></a>"), "");
  EXPECT_NE(CheckXml("<a>x < y</a>"), "");
  EXPECT_NE(CheckXml("<a>R&D</a>"), "");
  EXPECT_NE(CheckXml("<a t=\"1\" t=\"2\"/>"), "");
  EXPECT_NE(CheckXml("<a/><b/>"), "");
  EXPECT_NE(CheckXml("<a x=\"<\"/>"), "");
}

TEST(CourtSvg, PythonXmlParserAcceptsIt) {
  if (std::system("python3 -c 'import xml.etree.ElementTree' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "python3 with xml.etree is not available";
  }
  test::TempDir dir;
  const std::string path = (dir / "court.svg").string();
  ASSERT_TRUE(WriteCourtSvg(path, Sample()).ok());
  const std::string command =
      "python3 -c 'import sys, xml.etree.ElementTree as E; r = E.parse(sys.argv[1]).getroot(); "
      "sys.exit(0 if r.tag == \"{http://www.w3.org/2000/svg}svg\" else 3)' '" +
      path + "'";
  EXPECT_EQ(std::system(command.c_str()), 0);
}

TEST(CourtSvg, EveryPlayerAndEveryMarkIsDrawn) {
  const CourtPlot plot = Sample();
  const std::string svg = CourtSvg(plot);
  EXPECT_EQ(Count(svg, "<g class=\"player\""), plot.players.size());
  EXPECT_EQ(Count(svg, "<g class=\"mark "), plot.diagram.size());
  EXPECT_EQ(Count(svg, "class=\"mark mark-circle\""), 3u);
  EXPECT_EQ(Count(svg, "class=\"mark mark-pass\""), 1u);
  EXPECT_EQ(Count(svg, "class=\"mark mark-feint\""), 1u);
  EXPECT_EQ(Count(svg, "class=\"mark mark-path\""), 1u);
  EXPECT_EQ(Count(svg, "class=\"mark mark-shoot\""), 1u);
  EXPECT_EQ(Count(svg, "class=\"mark mark-screen\""), 1u);
  EXPECT_EQ(Count(svg, "class=\"arc arc-pass\""), 1u);
  EXPECT_EQ(Count(svg, "class=\"arc arc-shot\""), 1u);
  for (const std::string id : {"A1", "D1"}) {
    EXPECT_NE(svg.find("data-player=\"" + id + "\""), std::string::npos) << id;
    EXPECT_NE(svg.find(">" + id + "</text>"), std::string::npos) << id;
  }
  for (const std::string symbol : {"dribble", "pass", "shoot", "catch", "guard"}) {
    EXPECT_NE(svg.find(">" + symbol + "</text>"), std::string::npos) << symbol;
  }
  EXPECT_NE(svg.find("id=\"diagram\""), std::string::npos);
  EXPECT_NE(svg.find("id=\"synthesis\""), std::string::npos);
  EXPECT_NE(svg.find("id=\"legend\""), std::string::npos);
  // Diagram arrows are dashed (pass); ball flights dotted.
  EXPECT_NE(svg.find("stroke-dasharray=\"0.18 0.12\""), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray=\"0.01 0.14\""), std::string::npos);
  // Circles: red for offence, blue for defence (D1 is a defender through its path).
  EXPECT_NE(svg.find("stroke=\"#d62728\" stroke-width=\"0.06\""), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"#1f77b4\" stroke-width=\"0.06\""), std::string::npos);
}

TEST(CourtSvg, EscapesText) {
  CourtPlot plot = Sample();
  plot.players[0].labels.push_back({5, "a&b"});
  plot.title += std::string("\x01 bad \xFF utf8");
  const std::string svg = CourtSvg(plot);
  EXPECT_EQ(CheckXml(svg), "");
  EXPECT_EQ(svg.find("A<2>"), std::string::npos);
  EXPECT_EQ(svg.find("a&b"), std::string::npos);
  EXPECT_NE(svg.find("A&lt;2&gt;&amp;&quot;x&quot;"), std::string::npos);
  EXPECT_NE(svg.find("data-player=\"A&lt;2&gt;&amp;&quot;x&quot;\""), std::string::npos);
  EXPECT_NE(svg.find(">a&amp;b</text>"), std::string::npos);
  EXPECT_NE(svg.find("<title>Give &amp; go &lt;test&gt;\xEF\xBF\xBD bad \xEF\xBF\xBD utf8</title>"),
            std::string::npos);
  EXPECT_EQ(svg.find('\x01'), std::string::npos);
}

TEST(CourtSvg, ViewBoxHoldsEveryPointAndTheCourt) {
  const CourtPlot plot = Sample();
  const ViewBox box = ReadViewBox(CourtSvg(plot));
  // Rim at the origin, court opening towards +z: SVG coordinates are the court's.
  for (const CourtPlayerPath& player : plot.players) {
    for (const glm::vec2& p : player.path) EXPECT_TRUE(box.Contains(p)) << p.x << "," << p.y;
  }
  for (const CourtMark& mark : plot.diagram) {
    for (const glm::vec2& p : mark.points) EXPECT_TRUE(box.Contains(p)) << p.x << "," << p.y;
  }
  for (const CourtArc& arc : plot.arcs) {
    EXPECT_TRUE(box.Contains(arc.from));
    EXPECT_TRUE(box.Contains(arc.to));
  }
  // The half court: 15 m wide, baseline 1.575 m behind the rim, half-court line 14 m ahead.
  EXPECT_TRUE(box.Contains({-7.5f, -1.575f}));
  EXPECT_TRUE(box.Contains({7.5f, 12.425f}));
  EXPECT_GE(box.w, 15.0f);
  EXPECT_GE(box.h, 14.0f);
}

TEST(CourtSvg, CourtFollowsTheRimAndTheSideOfPlay) {
  // Rim at (2, 30), play towards −z: SVG = −(p − rim), the court turned half round.
  CourtPlot plot;
  plot.title = "mirror";
  plot.rim = {2.0f, 30.0f};
  CourtPlayerPath a{"A1", "offense", {{2.0f, 24.0f}, {3.0f, 26.0f}, {-6.0f, 20.0f}}, {{1, "run"}}};
  plot.players = {a};
  plot.diagram = {{CourtMark::Kind::kCircle, "A1", {{2.0f, 24.0f}}},
                  {CourtMark::Kind::kShoot, "A1", {{3.0f, 26.0f}, {2.0f, 30.0f}}}};
  const std::string svg = CourtSvg(plot);
  EXPECT_EQ(CheckXml(svg), "");
  const ViewBox box = ReadViewBox(svg);
  for (const glm::vec2& p : plot.players[0].path) {
    EXPECT_TRUE(box.Contains(-(p - plot.rim))) << p.x << "," << p.y;
  }
  // The rim is drawn at the origin and the court ahead of it (+y).
  EXPECT_NE(svg.find("<circle cx=\"0\" cy=\"0\" r=\"0.225\""), std::string::npos);
  EXPECT_LT(box.y, -1.575f);
  EXPECT_GT(box.y + box.h, 12.425f);
  // The circle mark at (2, 24) lands at (0, 6).
  EXPECT_NE(svg.find("<circle cx=\"0\" cy=\"6\" r=\"0.35\""), std::string::npos);
}

TEST(CourtSvg, EmptyPlotAndDegenerateInput) {
  EXPECT_EQ(CheckXml(CourtSvg({})), "");
  CourtPlot plot;
  plot.players = {{"A1", "offense", {}, {{3, "beyond the path"}}},
                  {"A2", "offense", {{1.0f, 2.0f}}, {{0, "one point"}}},
                  {"A3", "offense", {{std::nanf(""), 1.0f}, {1.0f, 1.0f}, {2.0f, 1.0f}}, {}}};
  plot.diagram = {{CourtMark::Kind::kPass, "A1", {{1.0f, 1.0f}}},  // too few points
                  {CourtMark::Kind::kPath, "A1", {}},
                  {CourtMark::Kind::kCircle, "Q", {{1.0f, 1.0f}}}};
  plot.arcs = {{{0.0f, 0.0f}, {0.0f, 0.0f}, false}};
  const std::string svg = CourtSvg(plot);
  EXPECT_EQ(CheckXml(svg), "");
  EXPECT_EQ(Count(svg, "<g class=\"mark "), 3u);
  EXPECT_EQ(Count(svg, "<g class=\"player\""), 3u);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("beyond the path"), std::string::npos);
  EXPECT_NE(svg.find("one point"), std::string::npos);
}

// Issue 22 item 16: Screen's crowd — A1 passing, catching and shooting where it stands, and A2,
// A3 and D2 meeting at the screen — gets labels that do not overlap one another or the diagram's
// circles, with leader lines to the ones moved away.
CourtPlot Crowd() {
  CourtPlot plot;
  plot.title = "Screen";
  plot.rim = {0.0f, 0.0f};
  CourtPlayerPath a1{
      "A1", "offense", {}, {{0, "idle"}, {1, "pass"}, {2, "catch"}, {3, "shoot"}, {4, "idle"}}};
  for (int f = 0; f < 5; ++f) a1.path.emplace_back(0.0f + 0.02f * f, 7.5f);
  CourtPlayerPath a2{"A2", "offense", {}, {{0, "walk"}, {9, "screen"}}};
  CourtPlayerPath a3{"A3", "offense", {}, {{0, "run"}, {9, "run"}}};
  CourtPlayerPath d2{"D2", "defense", {}, {{0, "guard"}, {9, "push"}}};
  for (int f = 0; f < 10; ++f) {
    const float s = static_cast<float>(f) / 9.0f;
    a2.path.emplace_back(3.0f - 0.6f * s, 4.0f - 0.2f * s);
    a3.path.emplace_back(2.0f + 0.45f * s, 4.5f - 0.7f * s);
    d2.path.emplace_back(2.7f - 0.2f * s, 3.3f + 0.4f * s);
  }
  plot.players = {a1, a2, a3, d2};
  using Kind = CourtMark::Kind;
  plot.diagram = {{Kind::kCircle, "A1", {{0.0f, 7.5f}}},
                  {Kind::kCircle, "A2", {{3.0f, 4.0f}}},
                  {Kind::kCircle, "A3", {{2.0f, 4.5f}}},
                  {Kind::kCircle, "D2", {{2.7f, 3.3f}}}};
  return plot;
}

TEST(CourtSvg, LabelsDoNotOverlap) {
  const CourtPlot plot = Crowd();
  const std::vector<CourtLabel> labels = LayoutCourtLabels(plot);
  ASSERT_EQ(labels.size(), 4u + 5u + 2u + 2u + 2u);  // 4 ids, 11 actions
  for (size_t i = 0; i < labels.size(); ++i) {
    const CourtLabel& a = labels[i];
    const glm::vec2 extent = EstimateTextBox(a.text, a.size, a.bold);
    EXPECT_NEAR(a.hi.x - a.lo.x, extent.x, 1e-4f) << a.text;
    for (size_t j = i + 1; j < labels.size(); ++j) {
      const CourtLabel& b = labels[j];
      const bool meet = a.lo.x < b.hi.x && b.lo.x < a.hi.x && a.lo.y < b.hi.y && b.lo.y < a.hi.y;
      EXPECT_FALSE(meet) << a.player << " '" << a.text << "' and " << b.player << " '" << b.text
                         << "'";
    }
    for (const CourtMark& mark : plot.diagram) {  // no label hides a diagram circle
      const glm::vec2 c = mark.points[0];
      const glm::vec2 nearest = glm::clamp(c, a.lo, a.hi);
      EXPECT_GT(glm::length(nearest - c), 0.35f)
          << a.text << " covers " << mark.player << "'s circle";
    }
  }
  // A1's five actions at one spot cannot all sit next to it: some are led out on lines.
  EXPECT_GE(
      std::count_if(labels.begin(), labels.end(), [](const CourtLabel& l) { return l.leader; }), 2);
  // The SVG draws each label at its box, and a line to the ones led out.
  const std::string svg = CourtSvg(plot);
  EXPECT_EQ(CheckXml(svg), "");
  const std::vector<test::SvgLabelBox> boxes = test::SvgLabelBoxes(svg);
  ASSERT_EQ(boxes.size(), labels.size());
  for (size_t i = 0; i < boxes.size(); ++i) {
    for (size_t j = i + 1; j < boxes.size(); ++j) {
      EXPECT_FALSE(boxes[i].Intersects(boxes[j])) << boxes[i].text << " / " << boxes[j].text;
    }
  }
  // The viewBox holds every label.
  const ViewBox view = ReadViewBox(svg);
  for (const test::SvgLabelBox& box : boxes) {
    EXPECT_TRUE(view.Contains({box.x0, box.y0}) && view.Contains({box.x1, box.y1})) << box.text;
  }
}

// A player idling in place: one label for the run of idles, not a starburst.
TEST(CourtSvg, RepeatedActionsInPlaceShareALabel) {
  CourtPlot plot;
  plot.rim = {0.0f, 0.0f};
  CourtPlayerPath a{"A1", "offense", {}, {}};
  for (int f = 0; f < 12; ++f) {
    a.path.emplace_back(0.01f * f, 6.0f);
    a.labels.push_back({static_cast<size_t>(f), f < 10 ? "idle" : "run"});
  }
  a.path.emplace_back(3.0f, 6.0f);
  a.labels.push_back({12, "run"});  // far from the other runs: its own label
  plot.players = {a};
  std::vector<std::string> texts;
  for (const CourtLabel& label : LayoutCourtLabels(plot)) texts.push_back(label.text);
  EXPECT_EQ(texts, (std::vector<std::string>{"A1", "idle \u00d710", "run \u00d72", "run"}));
  EXPECT_NE(CourtSvg(plot).find(">idle \u00d710</text>"), std::string::npos);
}

// Without a crowd, labels stay beside their points, as before: no leader lines.
TEST(CourtSvg, LonelyLabelsSitNextToTheirPoint) {
  CourtPlot plot;
  plot.rim = {0.0f, 0.0f};
  plot.players = {
      {"A1", "offense", {{-3.0f, 6.0f}, {-1.0f, 5.0f}, {1.0f, 4.0f}}, {{0, "walk"}, {2, "shoot"}}}};
  for (const CourtLabel& label : LayoutCourtLabels(plot)) {
    EXPECT_FALSE(label.leader) << label.text;
    const glm::vec2 nearest = glm::clamp(label.anchor, label.lo, label.hi);
    EXPECT_LT(glm::length(nearest - label.anchor), 0.2f) << label.text;
  }
}

TEST(CourtSvg, WritesTheFile) {
  test::TempDir dir;
  const std::string path = (dir / "court.svg").string();
  ASSERT_TRUE(WriteCourtSvg(path, Sample()).ok());
  EXPECT_EQ(test::ReadTextFile(path), CourtSvg(Sample()));
  EXPECT_FALSE(WriteCourtSvg((dir / "missing" / "court.svg").string(), Sample()).ok());
}

}  // namespace
}  // namespace mogra
