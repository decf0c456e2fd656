// A small software renderer for previews (issue 13): ray-cast capsules, spheres and flat
// rectangles over a floor shaded by a callback, with a depth buffer, blob shadows, Lambert
// shading and 2×2 supersampling; text from stb_easy_font. Enough to see a synthesised scene
// without a GPU or a browser. Units: metres, Y up; pixels in RGB8, row-major, top row first.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/result.h"

namespace mogra::raster {

struct Camera {
  glm::vec3 eye{0.0f, 2.0f, 10.0f}, target{0.0f};
  float fov_y_degrees = 45.0f;
};

struct Capsule {
  glm::vec3 a{0.0f}, b{0.0f};
  float radius = 0.05f;
  glm::vec3 colour{0.5f};  // linear 0-1
};

struct Sphere {
  glm::vec3 centre{0.0f};
  float radius = 0.1f;
  glm::vec3 colour{0.5f};
};

// A flat rectangle: corner + u + v (its sides).
struct Quad {
  glm::vec3 corner{0.0f}, u{1.0f, 0.0f, 0.0f}, v{0.0f, 1.0f, 0.0f};
  glm::vec3 colour{0.9f};
};

// A soft dark disc on the floor under something.
struct Shadow {
  glm::vec2 centre{0.0f};  // x, z
  float radius = 0.3f;
  float strength = 0.5f;
};

struct Scene3d {
  std::vector<Capsule> capsules;
  std::vector<Sphere> spheres;
  std::vector<Quad> quads;
  std::vector<Shadow> shadows;
  // The floor's colour at a ground point (x, z); null: no floor.
  std::function<glm::vec3(glm::vec2)> floor;
  glm::vec3 sky_top{0.55f, 0.62f, 0.72f}, sky_bottom{0.85f, 0.87f, 0.90f};
};

class Image {
 public:
  Image(int width, int height, glm::vec3 background = glm::vec3(1.0f));
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<uint8_t>& pixels() const { return rgb_; }
  void Set(int x, int y, glm::vec3 colour);
  void FillRect(int x, int y, int w, int h, glm::vec3 colour);
  // Text with stb_easy_font at `scale` × its 7-pixel-high glyphs, top-left at (x, y).
  void Text(int x, int y, const std::string& text, glm::vec3 colour, int scale = 2);
  static int TextWidth(const std::string& text, int scale = 2);
  // Renders `scene` seen by `camera` into the panel [x, x + w) × [y, y + h).
  void Render(const Scene3d& scene, const Camera& camera, int x, int y, int w, int h);
  // Where a world point lands in the panel last rendered with `camera` (false when behind).
  static bool Project(const Camera& camera, int w, int h, const glm::vec3& point, glm::vec2& out);
  // PNG bytes.
  Result<std::string> EncodePng() const;

 private:
  int width_, height_;
  std::vector<uint8_t> rgb_;
};

}  // namespace mogra::raster
