// EulerDegreesFromQuat inverts LocalRotation's composition for all six axis orders.
#include <gtest/gtest.h>

#include <random>

#include <glm/gtc/quaternion.hpp>

#include "core/euler.h"

namespace mogra {
namespace {

glm::quat Compose(const uint8_t (&axes)[3], const float (&degrees)[3]) {
  glm::quat q(1, 0, 0, 0);
  for (int k = 0; k < 3; ++k) {
    glm::vec3 axis(0.0f);
    axis[axes[k]] = 1.0f;
    q = q * glm::angleAxis(glm::radians(degrees[k]), axis);
  }
  return q;
}

TEST(Euler, RoundTripsEveryOrder) {
  const uint8_t orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> angle(-179.0f, 179.0f), middle(-89.0f, 89.0f);
  for (const auto& order : orders) {
    for (int trial = 0; trial < 500; ++trial) {
      const float in[3] = {angle(rng), middle(rng), angle(rng)};
      const glm::quat q = Compose(order, in);
      float out[3];
      EulerDegreesFromQuat(q, order, out);
      const glm::quat back = Compose(order, out);
      EXPECT_GT(std::abs(glm::dot(q, back)), 1.0f - 1e-5f)
          << int(order[0]) << int(order[1]) << int(order[2]);
      EXPECT_NEAR(out[1], in[1], 1e-2f);
    }
  }
}

TEST(Euler, GimbalLockStillReproducesTheRotation) {
  const uint8_t order[3] = {2, 0, 1};
  const float in[3] = {30.0f, 90.0f, 40.0f};
  const glm::quat q = Compose(order, in);
  float out[3];
  EulerDegreesFromQuat(q, order, out);
  EXPECT_GT(std::abs(glm::dot(q, Compose(order, out))), 1.0f - 1e-4f);
}

}  // namespace
}  // namespace mogra
