#include "core/euler.h"

#include <algorithm>
#include <cmath>

namespace mogra {

void EulerDegreesFromQuat(const glm::dquat& q, const uint8_t (&axes)[3], double (&degrees)[3]) {
  const glm::dmat3 m = glm::mat3_cast(glm::normalize(q));
  auto at = [&](int row, int column) { return m[column][row]; };  // glm is column-major
  const int i = axes[0], j = axes[1], k = axes[2];
  // +1 for the cyclic orders XYZ, YZX, ZXY; -1 for XZY, ZYX, YXZ.
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double sin_b = std::clamp(s * at(i, k), -1.0, 1.0);
  double a, b = std::asin(sin_b), c;
  if (std::abs(sin_b) < 0.9999999) {
    a = std::atan2(-s * at(j, k), at(k, k));
    c = std::atan2(-s * at(i, j), at(i, i));
  } else {  // gimbal lock: fold the last rotation into the first
    a = std::atan2(s * at(k, j), at(j, j));
    c = 0.0;
  }
  constexpr double kDegrees = 180.0 / 3.14159265358979323846;
  degrees[0] = a * kDegrees;
  degrees[1] = b * kDegrees;
  degrees[2] = c * kDegrees;
}

void EulerDegreesFromQuat(const glm::quat& q, const uint8_t (&axes)[3], float (&degrees)[3]) {
  double out[3];
  EulerDegreesFromQuat(glm::dquat(q), axes, out);
  for (int k = 0; k < 3; ++k) degrees[k] = static_cast<float>(out[k]);
}

bool SetLocalRotation(const Skeleton& skeleton, uint32_t joint, const glm::dquat& q,
                      std::span<float> frame) {
  const JointChannels& c = skeleton.channels(joint);
  if (c.rotation_count == 0) return false;
  uint8_t axes[3];
  int n = 0;
  for (uint8_t k = 0; k < c.rotation_count && n < 3; ++k) axes[n++] = c.rotation_axis[k];
  for (uint8_t a = 0; a < 3 && n < 3; ++a) {
    if (std::find(axes, axes + n, a) == axes + n) axes[n++] = a;
  }
  double degrees[3];
  EulerDegreesFromQuat(q, axes, degrees);
  for (uint8_t k = 0; k < c.rotation_count; ++k)
    frame[c.first + c.rotation_column[k]] = static_cast<float>(degrees[k]);
  return true;
}

bool SetLocalRotation(const Skeleton& skeleton, uint32_t joint, const glm::quat& q,
                      std::span<float> frame) {
  return SetLocalRotation(skeleton, joint, glm::dquat(q), frame);
}

void SetLocalTranslation(const Skeleton& skeleton, uint32_t joint, const glm::vec3& t,
                         std::span<float> frame) {
  const JointChannels& c = skeleton.channels(joint);
  for (int axis = 0; axis < 3; ++axis) {
    if (c.position[axis] >= 0) frame[c.first + c.position[axis]] = t[axis];
  }
}

}  // namespace mogra
