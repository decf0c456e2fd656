#include "synth/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/file_io.h"
#include "synth/court_dimensions.h"
#include "synth/player_colours.h"
#include "synth/raster.h"

namespace mogra {
namespace {

using raster::Camera;
using raster::Image;
using raster::Scene3d;

// A half court around the rim at the origin (metres; FIBA-like lines, as court.svg draws).
using namespace court;
constexpr float kLineHalfWidth = 0.03f;

constexpr int kTitleHeight = 44;
constexpr int kRowLabelWidth = 0;
constexpr int kGap = 4;

const glm::vec3 kWood(0.80f, 0.63f, 0.42f), kPaint(0.73f, 0.50f, 0.36f), kLine(0.97f);
const glm::vec3 kSkin(0.86f, 0.68f, 0.54f), kShoe(0.18f), kBall(0.95f, 0.45f, 0.08f);
float SegmentDistance2d(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
  const glm::vec2 ab = b - a;
  const float t = std::clamp(glm::dot(p - a, ab) / std::max(1e-9f, glm::dot(ab, ab)), 0.0f, 1.0f);
  return glm::length(p - (a + t * ab));
}

// Distance to an arc of radius r around c, between angles from and to (radians from +z
// towards +x, the diagram's heading convention).
float ArcDistance(glm::vec2 p, glm::vec2 c, float r, float from, float to) {
  const glm::vec2 d = p - c;
  const float angle = std::atan2(d.x, d.y);
  if (angle >= from && angle <= to) return std::abs(glm::length(d) - r);
  const glm::vec2 a = c + r * glm::vec2(std::sin(from), std::cos(from));
  const glm::vec2 b = c + r * glm::vec2(std::sin(to), std::cos(to));
  return std::min(glm::length(p - a), glm::length(p - b));
}

glm::vec3 CourtColour(glm::vec2 p, glm::vec2 rim) {
  const glm::vec2 q = p - rim;
  const float baseline = -kRimFromBaseline, midline = kDepth - kRimFromBaseline;
  if (q.x < -kHalfWidth - 1.5f || q.x > kHalfWidth + 1.5f || q.y < baseline - 1.5f ||
      q.y > midline + 1.5f)
    return glm::vec3(0.42f, 0.45f, 0.48f);  // beyond the court's apron
  glm::vec3 colour = kWood;
  // Planks: a faint stripe along z.
  colour *= 0.97f + 0.03f * std::sin(q.x * 26.0f);
  if (std::abs(q.x) < kKeyHalfWidth && q.y > baseline && q.y < baseline + kKeyDepth)
    colour = kPaint;
  if (std::abs(q.x) > kHalfWidth || q.y < baseline || q.y > midline)
    colour = glm::vec3(0.55f, 0.40f, 0.28f);
  const float pi = 3.14159265f;
  const float three_z = std::sqrt(kThreeRadius * kThreeRadius - kThreeSide * kThreeSide);
  const float three_angle = std::atan2(kThreeSide, three_z);
  float d = 1e9f;
  d = std::min(d, std::abs(q.y - baseline));  // baseline
  d = std::min(d, std::abs(q.y - midline));   // half-court line
  d = std::min(d, std::abs(std::abs(q.x) - kHalfWidth));
  const glm::vec2 key_a(-kKeyHalfWidth, baseline), key_b(-kKeyHalfWidth, baseline + kKeyDepth),
      key_c(kKeyHalfWidth, baseline + kKeyDepth), key_d(kKeyHalfWidth, baseline);
  d = std::min({d, SegmentDistance2d(q, key_a, key_b), SegmentDistance2d(q, key_b, key_c),
                SegmentDistance2d(q, key_c, key_d)});
  d = std::min(d,
               std::abs(glm::length(q - glm::vec2(0.0f, baseline + kKeyDepth)) - kFreeThrowRadius));
  d = std::min(d, ArcDistance(q, {0.0f, 0.0f}, kThreeRadius, -three_angle, three_angle));
  d = std::min(d, SegmentDistance2d(q, {kThreeSide, baseline}, {kThreeSide, three_z}));
  d = std::min(d, SegmentDistance2d(q, {-kThreeSide, baseline}, {-kThreeSide, three_z}));
  d = std::min(d, ArcDistance(q, {0.0f, 0.0f}, kRestrictedRadius, -pi / 2, pi / 2));
  d = std::min(d, std::abs(glm::length(q - glm::vec2(0.0f, midline)) - kFreeThrowRadius));
  // Outside the court edges, only the lines themselves.
  if (std::abs(q.x) > kHalfWidth + kLineHalfWidth || q.y < baseline - kLineHalfWidth ||
      q.y > midline + kLineHalfWidth)
    return colour;
  const float w = std::clamp((d - kLineHalfWidth) / 0.02f + 0.5f, 0.0f, 1.0f);
  return glm::mix(kLine, colour, w);
}

void AddBasket(Scene3d& scene, glm::vec2 rim) {
  const float board_z = rim.y - kRimFromBaseline + kBackboardFromBaseline;
  raster::Quad board;
  board.corner = {rim.x - kBackboardHalfWidth, 2.9f, board_z};
  board.u = {2.0f * kBackboardHalfWidth, 0.0f, 0.0f};
  board.v = {0.0f, 1.05f, 0.0f};
  board.colour = glm::vec3(0.95f);
  scene.quads.push_back(board);
  const glm::vec3 red(0.85f, 0.25f, 0.1f), grey(0.35f);
  // The board's frame and the shooter's square.
  const float y0 = 2.9f, y1 = 3.95f, x0 = rim.x - kBackboardHalfWidth,
              x1 = rim.x + kBackboardHalfWidth, z = board_z + 0.01f;
  for (auto [a, b] : {std::pair{glm::vec3(x0, y0, z), glm::vec3(x1, y0, z)},
                      {glm::vec3(x0, y1, z), glm::vec3(x1, y1, z)},
                      {glm::vec3(x0, y0, z), glm::vec3(x0, y1, z)},
                      {glm::vec3(x1, y0, z), glm::vec3(x1, y1, z)},
                      {glm::vec3(rim.x - 0.3f, 3.05f, z), glm::vec3(rim.x + 0.3f, 3.05f, z)},
                      {glm::vec3(rim.x - 0.3f, 3.5f, z), glm::vec3(rim.x + 0.3f, 3.5f, z)},
                      {glm::vec3(rim.x - 0.3f, 3.05f, z), glm::vec3(rim.x - 0.3f, 3.5f, z)},
                      {glm::vec3(rim.x + 0.3f, 3.05f, z), glm::vec3(rim.x + 0.3f, 3.5f, z)}}) {
    scene.capsules.push_back({a, b, 0.02f, red});
  }
  // Pole and arm behind the baseline.
  const float pole_z = rim.y - kRimFromBaseline - 1.0f;
  scene.capsules.push_back({{rim.x, 0.0f, pole_z}, {rim.x, 3.4f, pole_z}, 0.09f, grey});
  scene.capsules.push_back({{rim.x, 3.4f, pole_z}, {rim.x, 3.4f, board_z - 0.02f}, 0.06f, grey});
  scene.shadows.push_back({{rim.x, pole_z}, 0.4f, 0.3f});
  // The rim, its bracket and the net.
  constexpr int kSegments = 20;
  for (int k = 0; k < kSegments; ++k) {
    const float a = 2.0f * 3.14159265f * k / kSegments,
                b = 2.0f * 3.14159265f * (k + 1) / kSegments;
    scene.capsules.push_back(
        {{rim.x + kRimRadius * std::sin(a), kRimHeight, rim.y + kRimRadius * std::cos(a)},
         {rim.x + kRimRadius * std::sin(b), kRimHeight, rim.y + kRimRadius * std::cos(b)},
         0.012f,
         glm::vec3(0.95f, 0.35f, 0.05f)});
    if (k % 2 == 0) {
      scene.capsules.push_back(
          {{rim.x + kRimRadius * std::sin(a), kRimHeight, rim.y + kRimRadius * std::cos(a)},
           {rim.x + 0.6f * kRimRadius * std::sin(b), kRimHeight - 0.42f,
            rim.y + 0.6f * kRimRadius * std::cos(b)},
           0.005f,
           glm::vec3(0.97f)});
    }
  }
  scene.capsules.push_back({{rim.x, kRimHeight, rim.y - kRimRadius},
                            {rim.x, kRimHeight, board_z},
                            0.015f,
                            glm::vec3(0.95f, 0.35f, 0.05f)});
}

glm::vec3 PartColour(CapsulePart part, Srgb8 jersey) {
  switch (part) {
    case CapsulePart::kHead:
    case CapsulePart::kNeck:
    case CapsulePart::kForearm:
    case CapsulePart::kHand:
    case CapsulePart::kShin:
      return kSkin;
    case CapsulePart::kFoot:
      return kShoe;
    case CapsulePart::kThigh:
    case CapsulePart::kPelvis:
      return DisplayColour(ShortsColour(jersey));
    default:
      return DisplayColour(jersey);
  }
}

Scene3d SceneAt(const SynthesisOutcome& o, uint32_t frame) {
  Scene3d scene;
  const glm::vec2 rim = o.problem.rim;
  scene.floor = [rim](glm::vec2 p) { return CourtColour(p, rim); };
  AddBasket(scene, rim);
  const SceneBodies& bodies = o.bodies;
  for (uint32_t c = 0; c < bodies.players; ++c) {
    const std::span<const glm::vec3> body = bodies.at(c, frame);
    const Srgb8 jersey = PlayerColour(o.problem, c);
    for (const BodyCapsule& k : bodies.model.capsules)
      scene.capsules.push_back({body[k.a], body[k.b], k.radius, PartColour(k.part, jersey)});
    scene.shadows.push_back({bodies.pelvis(c, frame), 0.45f, 0.35f});
  }
  if (frame < o.ball.position.size()) {
    const glm::vec3 ball = o.ball.position[frame];
    scene.spheres.push_back({ball, kBallRadius, kBall});
    scene.shadows.push_back({{ball.x, ball.z}, 0.16f, 0.45f / (1.0f + ball.y)});
  }
  return scene;
}

// The two views, framed on where the play happens (every player's pelvis at every frame, the
// ball, the rim): from half court, above and behind the play, and from the sideline.
struct Framing {
  glm::vec2 lo{1e9f}, hi{-1e9f};
  void Add(glm::vec2 p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
};

Framing FrameScene(const SynthesisOutcome& o) {
  Framing f;
  f.Add(o.problem.rim);
  for (uint32_t c = 0; c < o.bodies.players; ++c) {
    for (uint32_t k = 0; k < o.bodies.frames; ++k) f.Add(o.bodies.pelvis(c, k));
  }
  for (const glm::vec3& b : o.ball.position) f.Add({b.x, b.z});
  return f;
}

Camera CourtView(const Framing& f) {
  const glm::vec2 centre = 0.5f * (f.lo + f.hi);
  const float radius = 0.5f * glm::length(f.hi - f.lo) + 1.2f;
  const float fov = 40.0f, elevation = 0.62f;  // radians, about 35°
  const float distance = radius / std::tan(fov * 3.14159265f / 360.0f);
  const glm::vec3 target(centre.x, 0.6f, centre.y);
  return {target + distance * glm::vec3(0.0f, std::sin(elevation), std::cos(elevation)), target,
          fov};
}

Camera SideView(const Framing& f) {
  const glm::vec2 centre = 0.5f * (f.lo + f.hi);
  // The sideline camera sees the play's extent along z (and the rim's height).
  const float half = std::max(0.5f * (f.hi.y - f.lo.y) + 1.0f, 2.6f);
  const float fov = 36.0f, elevation = 0.12f;
  const float distance =
      1.1f * half / std::tan(fov * 3.14159265f / 360.0f) / (4.0f / 3.0f) + (f.hi.x - centre.x);
  const glm::vec3 target(centre.x, 1.3f, centre.y);
  return {target + distance * glm::vec3(std::cos(elevation), std::sin(elevation), 0.0f), target,
          fov};
}

}  // namespace

std::vector<uint32_t> ContactSheetFrames(uint32_t scene_frames, uint32_t moments) {
  std::vector<uint32_t> frames;
  if (scene_frames == 0 || moments == 0) return frames;
  if (moments == 1 || scene_frames == 1) return {0};
  for (uint32_t k = 0; k < moments; ++k) {
    const uint32_t f = static_cast<uint32_t>(
        std::lround(static_cast<double>(k) * (scene_frames - 1) / (moments - 1)));
    if (frames.empty() || f != frames.back()) frames.push_back(f);
  }
  return frames;
}

Result<std::string> RenderContactSheet(const SynthesisOutcome& o,
                                       const ContactSheetOptions& options) {
  if (o.bodies.frames == 0 || o.bodies.players == 0) {
    return MakeError(ErrorCode::kInvalidInput, "contact sheet: the scene has no motion");
  }
  const std::vector<uint32_t> frames = options.frames.empty()
                                           ? ContactSheetFrames(o.bodies.frames, options.moments)
                                           : options.frames;
  for (uint32_t f : frames) {
    if (f >= o.bodies.frames) {
      return MakeError(ErrorCode::kInvalidInput, "contact sheet: frame " + std::to_string(f) +
                                                     " is past the scene's last (" +
                                                     std::to_string(o.bodies.frames - 1) + ")");
    }
  }
  const int pw = std::max(64, options.panel_width), ph = std::max(48, options.panel_height);
  const int moments = static_cast<int>(frames.size());
  const int columns = std::max(1, std::min(static_cast<int>(options.columns), moments));
  const int groups = (moments + columns - 1) / columns;  // each: a court row and a side row
  const int width = kRowLabelWidth + columns * pw + (columns + 1) * kGap;
  const int height = kTitleHeight + 2 * groups * (ph + kGap) + kGap + 22;
  Image image(width, height, glm::vec3(0.12f));
  const double ft = o.library.frame_time;
  char title[256];
  std::snprintf(title, sizeof title, "%s  -  %u players, %u frames (%.2f s)",
                o.problem.name.empty() ? "scene" : o.problem.name.c_str(), o.bodies.players,
                o.bodies.frames, o.bodies.frames * ft);
  image.Text(kGap + 2, 6, title, glm::vec3(1.0f), 3);
  if (!options.subtitle.empty()) image.Text(kGap + 2, 30, options.subtitle, glm::vec3(0.75f), 1);
  const Framing framing = FrameScene(o);
  const Camera views[2] = {CourtView(framing), SideView(framing)};
  for (int moment = 0; moment < moments; ++moment) {
    const uint32_t frame = frames[static_cast<size_t>(moment)];
    const Scene3d scene = SceneAt(o, frame);
    const int column = moment % columns, group = moment / columns;
    for (int row = 0; row < 2; ++row) {
      const int x = kRowLabelWidth + kGap + column * (pw + kGap);
      const int y = kTitleHeight + kGap + (2 * group + row) * (ph + kGap);
      image.Render(scene, views[row], x, y, pw, ph);
      char label[64];
      std::snprintf(label, sizeof label, "%.2f s  frame %u", frame * ft, frame);
      image.FillRect(x, y, Image::TextWidth(label, 2) + 8, 18, glm::vec3(0.1f));
      image.Text(x + 4, y + 3, label, glm::vec3(1.0f), 2);
      for (uint32_t c = 0; c < o.bodies.players; ++c) {
        glm::vec3 top = o.bodies.at(c, frame)[o.bodies.model.head];
        top.y += 0.42f;
        glm::vec2 p;
        if (!Image::Project(views[row], pw, ph, top, p)) continue;
        const std::string& id = o.problem.characters[c].id;
        const int tx = x + static_cast<int>(p.x) - Image::TextWidth(id, 2) / 2;
        const int ty = y + static_cast<int>(p.y) - 10;
        if (tx < x || ty < y + 18 || tx + Image::TextWidth(id, 2) > x + pw || ty + 14 > y + ph)
          continue;
        image.Text(tx + 1, ty + 1, id, glm::vec3(0.0f), 2);
        image.Text(tx, ty, id, DisplayColour(PlayerColour(o.problem, c)) * 0.5f + glm::vec3(0.5f),
                   2);
      }
    }
  }
  const int legend_y = kTitleHeight + 2 * groups * (ph + kGap) + kGap + 4;
  image.Text(kGap + 2, legend_y,
             "Each moment from half court (above) and from the sideline (below). Bodies: the "
             "collision capsules of the motions in scene.glb, in each player's kit (warm: offence, "
             "cool: defence); orange: the ball.",
             glm::vec3(0.75f), 1);
  return image.EncodePng();
}

Status WriteContactSheet(const std::string& path, const SynthesisOutcome& outcome,
                         const ContactSheetOptions& options) {
  auto png = RenderContactSheet(outcome, options);
  if (!png.ok()) return png.error();
  return WriteFileAtomically(path, png.value());
}

}  // namespace mogra
