#include "importers/bvh_writer.h"

#include <charconv>
#include <vector>

#include "core/file_io.h"

namespace mogra {
namespace {

// Indentation is cosmetic; capping it keeps a 10,000-deep chain linear in size.
constexpr size_t kMaxIndent = 32;

void AppendFloat(std::string& out, float value) {
  char buffer[32];
  if (value == 0.0f) value = 0.0f;  // "-0" reads back the same, but "0" is what tools expect
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void AppendDouble(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void Indent(std::string& out, size_t depth) {
  out.append(std::min(depth, kMaxIndent), '\t');
}

void AppendOffset(std::string& out, size_t depth, const glm::vec3& offset, double inverse) {
  Indent(out, depth);
  out += "OFFSET";
  for (int axis = 0; axis < 3; ++axis) {
    out += ' ';
    AppendFloat(out, static_cast<float>(offset[axis] * inverse));
  }
  out += '\n';
}

void AppendJointHeader(std::string& out, const Skeleton& skeleton, uint32_t joint, size_t depth,
                       double inverse) {
  Indent(out, depth);
  out += joint == 0 ? "ROOT " : "JOINT ";
  out += skeleton.name(joint);
  out += '\n';
  Indent(out, depth);
  out += "{\n";
  AppendOffset(out, depth + 1, skeleton.offset(joint), inverse);
  Indent(out, depth + 1);
  const auto types = skeleton.channel_types(joint);
  out += "CHANNELS ";
  out += std::to_string(types.size());
  for (ChannelType type : types) {
    out += ' ';
    out += ChannelTypeName(type);
  }
  out += '\n';
}

void AppendHierarchy(std::string& out, const Skeleton& skeleton, double inverse) {
  const uint32_t n = skeleton.joint_count();
  std::vector<std::vector<const EndSite*>> sites(n);
  for (const EndSite& site : skeleton.end_sites()) sites[site.parent].push_back(&site);

  // Joints are parents-first in file order: walk them with a stack of open blocks.
  std::vector<uint32_t> open;
  auto close_top = [&] {
    const uint32_t joint = open.back();
    const size_t depth = open.size();
    for (const EndSite* site : sites[joint]) {
      Indent(out, depth);
      out += "End Site\n";
      Indent(out, depth);
      out += "{\n";
      AppendOffset(out, depth + 1, site->offset, inverse);
      Indent(out, depth);
      out += "}\n";
    }
    Indent(out, depth - 1);
    out += "}\n";
    open.pop_back();
  };
  out += "HIERARCHY\n";
  for (uint32_t j = 0; j < n; ++j) {
    while (!open.empty() && static_cast<int32_t>(open.back()) != skeleton.parent(j)) close_top();
    AppendJointHeader(out, skeleton, j, open.size(), inverse);
    open.push_back(j);
  }
  while (!open.empty()) close_top();
}

}  // namespace

std::string WriteBvh(const Skeleton& skeleton, const Motion& motion, double metres_per_unit) {
  const double inverse = 1.0 / metres_per_unit;
  std::string out;
  out.reserve(static_cast<size_t>(motion.frame_count()) * motion.channel_count() * 9 + 4096);
  AppendHierarchy(out, skeleton, inverse);

  out += "MOTION\nFrames: ";
  out += std::to_string(motion.frame_count());
  out += "\nFrame Time: ";
  AppendDouble(out, motion.frame_time());
  out += '\n';

  const uint32_t channels = skeleton.channel_count();
  std::vector<double> column_scale(channels, 1.0);
  for (uint32_t c = 0; c < channels; ++c) {
    if (IsPosition(skeleton.ChannelTypeAt(c))) column_scale[c] = inverse;
  }
  for (uint32_t f = 0; f < motion.frame_count(); ++f) {
    const auto frame = motion.frame(f);
    for (uint32_t c = 0; c < channels; ++c) {
      if (c > 0) out += ' ';
      const float value =
          column_scale[c] == 1.0 ? frame[c] : static_cast<float>(frame[c] * column_scale[c]);
      AppendFloat(out, value);
    }
    out += '\n';
  }
  return out;
}

Status WriteBvhFile(const std::string& path, const Skeleton& skeleton, const Motion& motion,
                    double metres_per_unit) {
  return WriteFileAtomically(path, WriteBvh(skeleton, motion, metres_per_unit));
}

}  // namespace mogra
