#include "synth/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

// stb_easy_font: the preview's text (Debian's libstb-dev, header-only).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

#include "synth/png.h"

namespace mogra::raster {
namespace {

constexpr int kSupersample = 2;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

struct Basis {
  glm::vec3 eye, forward, right, up;
  float tan_half, aspect;
};

Basis MakeBasis(const Camera& camera, int w, int h) {
  Basis b;
  b.eye = camera.eye;
  b.forward = glm::normalize(camera.target - camera.eye);
  b.right = glm::normalize(glm::cross(b.forward, glm::vec3(0.0f, 1.0f, 0.0f)));
  b.up = glm::cross(b.right, b.forward);
  b.tan_half = std::tan(camera.fov_y_degrees * 3.14159265f / 360.0f);
  b.aspect = static_cast<float>(w) / static_cast<float>(h);
  return b;
}

glm::vec3 RayThrough(const Basis& b, float px, float py, int w, int h) {
  const float x = (2.0f * px / static_cast<float>(w) - 1.0f) * b.tan_half * b.aspect;
  const float y = (1.0f - 2.0f * py / static_cast<float>(h)) * b.tan_half;
  return glm::normalize(b.forward + x * b.right + y * b.up);
}

// Pixel position of a point, and its depth along the view axis.
bool ProjectPoint(const Basis& b, int w, int h, const glm::vec3& p, glm::vec2& out, float& depth) {
  const glm::vec3 d = p - b.eye;
  depth = glm::dot(d, b.forward);
  if (depth <= 0.05f) return false;
  const float x = glm::dot(d, b.right) / (depth * b.tan_half * b.aspect);
  const float y = glm::dot(d, b.up) / (depth * b.tan_half);
  out = {(x + 1.0f) * 0.5f * static_cast<float>(w), (1.0f - y) * 0.5f * static_cast<float>(h)};
  return true;
}

// Ray–capsule: the nearest t > 0, or −1 (a cylinder with hemispherical caps).
float HitCapsule(const glm::vec3& ro, const glm::vec3& rd, const glm::vec3& pa, const glm::vec3& pb,
                 float r) {
  const glm::vec3 ba = pb - pa, oa = ro - pa;
  const float baba = glm::dot(ba, ba), bard = glm::dot(ba, rd), baoa = glm::dot(ba, oa);
  const float rdoa = glm::dot(rd, oa), oaoa = glm::dot(oa, oa);
  const float a = baba - bard * bard;
  if (a > 1e-9f) {
    const float b = baba * rdoa - baoa * bard, c = baba * oaoa - baoa * baoa - r * r * baba;
    const float h = b * b - a * c;
    if (h < 0.0f) return -1.0f;
    const float t = (-b - std::sqrt(h)) / a;
    const float y = baoa + t * bard;
    if (y > 0.0f && y < baba && t > 0.0f) return t;
  }
  // The caps: the sphere at the nearer end of the hit along the axis.
  float best = -1.0f;
  for (const glm::vec3* end : {&pa, &pb}) {
    const glm::vec3 oc = ro - *end;
    const float b = glm::dot(rd, oc), c = glm::dot(oc, oc) - r * r, h = b * b - c;
    if (h < 0.0f) continue;
    const float t = -b - std::sqrt(h);
    if (t > 0.0f && (best < 0.0f || t < best)) best = t;
  }
  return best;
}

glm::vec3 CapsuleNormal(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b) {
  const glm::vec3 ba = b - a, pa = p - a;
  const float length2 = glm::dot(ba, ba);
  const float h = length2 > 0.0f ? std::clamp(glm::dot(pa, ba) / length2, 0.0f, 1.0f) : 0.0f;
  const glm::vec3 n = pa - h * ba;
  const float l = glm::length(n);
  return l > 1e-6f ? n / l : glm::vec3(0.0f, 1.0f, 0.0f);
}

float HitSphere(const glm::vec3& ro, const glm::vec3& rd, const glm::vec3& c, float r) {
  const glm::vec3 oc = ro - c;
  const float b = glm::dot(rd, oc), h = b * b - (glm::dot(oc, oc) - r * r);
  if (h < 0.0f) return -1.0f;
  const float t = -b - std::sqrt(h);
  return t > 0.0f ? t : -1.0f;
}

glm::vec3 Shade(const glm::vec3& colour, const glm::vec3& normal, const glm::vec3& view) {
  const glm::vec3 light = glm::normalize(glm::vec3(0.35f, 1.0f, 0.45f));
  const float diffuse = std::max(0.0f, glm::dot(normal, light));
  const glm::vec3 half = glm::normalize(light - view);
  const float specular = std::pow(std::max(0.0f, glm::dot(normal, half)), 24.0f);
  return glm::min(colour * (0.38f + 0.62f * diffuse) + glm::vec3(0.18f * specular),
                  glm::vec3(1.0f));
}

// Pixel bounds of a bounding sphere, clamped to the panel; false when off screen.
bool ScreenBounds(const Basis& b, int w, int h, const glm::vec3& centre, float radius, int& x0,
                  int& y0, int& x1, int& y1) {
  glm::vec2 p;
  float depth = 0.0f;
  const glm::vec3 d = centre - b.eye;
  if (glm::dot(d, b.forward) < radius + 0.05f) {  // around or behind the eye: the whole panel
    x0 = 0, y0 = 0, x1 = w - 1, y1 = h - 1;
    return glm::dot(d, b.forward) > -radius;
  }
  if (!ProjectPoint(b, w, h, centre, p, depth)) return false;
  const float pixels = radius / (depth * b.tan_half) * 0.5f * static_cast<float>(h) * 1.15f + 2.0f;
  x0 = std::max(0, static_cast<int>(p.x - pixels));
  x1 = std::min(w - 1, static_cast<int>(p.x + pixels));
  y0 = std::max(0, static_cast<int>(p.y - pixels));
  y1 = std::min(h - 1, static_cast<int>(p.y + pixels));
  return x0 <= x1 && y0 <= y1;
}

}  // namespace

Image::Image(int width, int height, glm::vec3 background)
    : width_(width), height_(height), rgb_(static_cast<size_t>(width) * height * 3) {
  FillRect(0, 0, width, height, background);
}

void Image::Set(int x, int y, glm::vec3 colour) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  uint8_t* p = &rgb_[(static_cast<size_t>(y) * width_ + x) * 3];
  for (int k = 0; k < 3; ++k)
    p[k] = static_cast<uint8_t>(std::lround(std::clamp(colour[k], 0.0f, 1.0f) * 255.0f));
}

void Image::FillRect(int x, int y, int w, int h, glm::vec3 colour) {
  for (int j = std::max(0, y); j < std::min(height_, y + h); ++j) {
    for (int i = std::max(0, x); i < std::min(width_, x + w); ++i) Set(i, j, colour);
  }
}

void Image::Text(int x, int y, const std::string& text, glm::vec3 colour, int scale) {
  std::string copy = text.substr(0, 200);
  // stb_easy_font: at most 270 bytes of vertices per character.
  std::vector<float> buffer((copy.size() + 1) * 270 / sizeof(float) + 16);
  const int quads = stb_easy_font_print(0.0f, 0.0f, copy.data(), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size() * sizeof(float)));
  const float* v = buffer.data();
  for (int q = 0; q < quads; ++q) {
    const float* quad = v + static_cast<ptrdiff_t>(q) * 16;  // 4 vertices × (x, y, z, colour)
    const float qx0 = std::min(quad[0], quad[8]), qx1 = std::max(quad[0], quad[8]);
    const float qy0 = std::min(quad[1], quad[9]), qy1 = std::max(quad[1], quad[9]);
    FillRect(x + static_cast<int>(qx0 * scale), y + static_cast<int>(qy0 * scale),
             static_cast<int>((qx1 - qx0) * scale), static_cast<int>((qy1 - qy0) * scale), colour);
  }
}

int Image::TextWidth(const std::string& text, int scale) {
  std::string copy = text.substr(0, 200);
  return stb_easy_font_width(copy.data()) * scale;
}

bool Image::Project(const Camera& camera, int w, int h, const glm::vec3& point, glm::vec2& out) {
  float depth = 0.0f;
  return ProjectPoint(MakeBasis(camera, w, h), w, h, point, out, depth);
}

void Image::Render(const Scene3d& scene, const Camera& camera, int px, int py, int pw, int ph) {
  const int w = pw * kSupersample, h = ph * kSupersample;
  const Basis b = MakeBasis(camera, w, h);
  std::vector<glm::vec3> colour(static_cast<size_t>(w) * h);
  std::vector<float> depth(static_cast<size_t>(w) * h, kInfinity);
  // Floor and sky.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const glm::vec3 rd =
          RayThrough(b, static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f, w, h);
      const size_t i = static_cast<size_t>(y) * w + x;
      if (scene.floor && rd.y < -1e-4f) {
        const float t = -b.eye.y / rd.y;
        const glm::vec3 hit = b.eye + t * rd;
        float shade = 1.0f;
        for (const Shadow& s : scene.shadows) {
          const float d = glm::length(glm::vec2(hit.x, hit.z) - s.centre) / s.radius;
          if (d < 1.0f) shade *= 1.0f - s.strength * (1.0f - d * d);
        }
        colour[i] = scene.floor({hit.x, hit.z}) * shade;
        depth[i] = t;
      } else {
        const float u = std::clamp(rd.y * 2.0f, 0.0f, 1.0f);
        colour[i] = glm::mix(scene.sky_bottom, scene.sky_top, u);
      }
    }
  }
  auto each_pixel = [&](const glm::vec3& centre, float radius, auto&& hit) {
    int x0, y0, x1, y1;
    if (!ScreenBounds(b, w, h, centre, radius, x0, y0, x1, y1)) return;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const glm::vec3 rd =
            RayThrough(b, static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f, w, h);
        const size_t i = static_cast<size_t>(y) * w + x;
        hit(rd, colour[i], depth[i]);
      }
    }
  };
  for (const Capsule& c : scene.capsules) {
    const glm::vec3 mid = 0.5f * (c.a + c.b);
    each_pixel(mid, 0.5f * glm::length(c.b - c.a) + c.radius,
               [&](const glm::vec3& rd, glm::vec3& out, float& z) {
                 const float t = HitCapsule(b.eye, rd, c.a, c.b, c.radius);
                 if (t <= 0.0f || t >= z) return;
                 z = t;
                 out = Shade(c.colour, CapsuleNormal(b.eye + t * rd, c.a, c.b), rd);
               });
  }
  for (const Sphere& s : scene.spheres) {
    each_pixel(s.centre, s.radius, [&](const glm::vec3& rd, glm::vec3& out, float& z) {
      const float t = HitSphere(b.eye, rd, s.centre, s.radius);
      if (t <= 0.0f || t >= z) return;
      z = t;
      out = Shade(s.colour, glm::normalize(b.eye + t * rd - s.centre), rd);
    });
  }
  for (const Quad& q : scene.quads) {
    const glm::vec3 centre = q.corner + 0.5f * (q.u + q.v);
    glm::vec3 n = glm::normalize(glm::cross(q.u, q.v));
    each_pixel(centre, 0.5f * glm::length(q.u + q.v) + 0.01f,
               [&](const glm::vec3& rd, glm::vec3& out, float& z) {
                 const float denominator = glm::dot(rd, n);
                 if (std::abs(denominator) < 1e-6f) return;
                 const float t = glm::dot(q.corner - b.eye, n) / denominator;
                 if (t <= 0.0f || t >= z) return;
                 const glm::vec3 local = b.eye + t * rd - q.corner;
                 const float s = glm::dot(local, q.u) / glm::dot(q.u, q.u);
                 const float r = glm::dot(local, q.v) / glm::dot(q.v, q.v);
                 if (s < 0.0f || s > 1.0f || r < 0.0f || r > 1.0f) return;
                 z = t;
                 out = Shade(q.colour, denominator < 0.0f ? n : -n, rd);
               });
  }
  // Down-sample into the panel.
  for (int y = 0; y < ph; ++y) {
    for (int x = 0; x < pw; ++x) {
      glm::vec3 sum(0.0f);
      for (int j = 0; j < kSupersample; ++j) {
        for (int i = 0; i < kSupersample; ++i) {
          sum += colour[static_cast<size_t>(y * kSupersample + j) * w +
                        static_cast<size_t>(x * kSupersample + i)];
        }
      }
      Set(px + x, py + y, sum / static_cast<float>(kSupersample * kSupersample));
    }
  }
}

Result<std::string> Image::EncodePng() const {
  return EncodePngRgb8(width_, height_, rgb_.data());
}

}  // namespace mogra::raster
