#include "tests/support/reference_fk.h"

#include <cmath>

namespace mogra::test {
namespace {

Mat4 Identity() {
  return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

Mat4 Multiply(const Mat4& a, const Mat4& b) {
  Mat4 out{};
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += a[r * 4 + k] * b[k * 4 + c];
      out[r * 4 + c] = sum;
    }
  }
  return out;
}

Mat4 Rotation(int axis, double degrees) {
  const double a = degrees * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
  Mat4 m = Identity();
  if (axis == 0) {  // X
    m[5] = c, m[6] = -s, m[9] = s, m[10] = c;
  } else if (axis == 1) {  // Y
    m[0] = c, m[2] = s, m[8] = -s, m[10] = c;
  } else {  // Z
    m[0] = c, m[1] = -s, m[4] = s, m[5] = c;
  }
  return m;
}

}  // namespace

std::vector<std::array<double, 3>> ReferencePositions(const RawBvh& bvh, size_t root,
                                                      uint32_t frame, double scale) {
  const RawSkeleton& skeleton = bvh.skeletons[root];
  const float* values =
      bvh.values.data() + static_cast<size_t>(frame) * bvh.channel_count + bvh.first_column[root];
  std::vector<Mat4> global(skeleton.joints.size());
  std::vector<std::array<double, 3>> positions(skeleton.joints.size());
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    const RawJoint& joint = skeleton.joints[j];
    double translation[3] = {joint.offset.x, joint.offset.y, joint.offset.z};
    Mat4 rotation = Identity();
    for (ChannelType type : joint.channels) {
      const double value = *values++;
      const int axis = static_cast<int>(type) % 3;
      if (static_cast<int>(type) < 3) {
        translation[axis] = value;
      } else {
        rotation = Multiply(rotation, Rotation(axis, value));
      }
    }
    Mat4 local = rotation;
    for (int axis = 0; axis < 3; ++axis) local[axis * 4 + 3] = translation[axis] * scale;
    global[j] = joint.parent < 0 ? local : Multiply(global[joint.parent], local);
    positions[j] = {global[j][3], global[j][7], global[j][11]};
  }
  return positions;
}

}  // namespace mogra::test
