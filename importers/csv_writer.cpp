#include "importers/csv_writer.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <string_view>
#include <vector>

#include "core/file_io.h"
#include "core/fk.h"

namespace mogra {
namespace {

// FK runs in blocks of frames so memory stays bounded on long takes.
constexpr uint32_t kFramesPerBlock = 256;

template <class T>
void AppendNumber(std::string& out, T value) {
  char buffer[32];
  if (value == T(0)) value = T(0);  // "-0" is noise in a spreadsheet
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void AppendField(std::string& out, std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) {
    out += field;
    return;
  }
  out += '"';
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

void AppendHeader(std::string& out, const Skeleton& skeleton) {
  out += "frame,time";
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    for (const char* axis : {".x", ".y", ".z"}) {
      out += ',';
      AppendField(out, skeleton.name(j) + axis);
    }
  }
  out += '\n';
}

}  // namespace

std::string WritePositionsCsv(const Skeleton& skeleton, const Motion& motion) {
  assert(motion.channel_count() == skeleton.channel_count());
  const uint32_t joints = skeleton.joint_count();
  std::string out;
  // About 10 characters a number; a guess that saves most reallocations.
  out.reserve(static_cast<size_t>(motion.frame_count()) * (joints * 3 + 2) * 10 + 64);
  AppendHeader(out, skeleton);
  std::vector<glm::vec3> positions(static_cast<size_t>(kFramesPerBlock) * joints);
  for (uint32_t first = 0; first < motion.frame_count(); first += kFramesPerBlock) {
    const uint32_t end = std::min(motion.frame_count(), first + kFramesPerBlock);
    ComputeGlobalPoses(skeleton, motion, first, end, positions, {});
    for (uint32_t f = first; f < end; ++f) {
      AppendNumber(out, f);
      out += ',';
      AppendNumber(out, f * motion.frame_time());
      const glm::vec3* row = positions.data() + static_cast<size_t>(f - first) * joints;
      for (uint32_t j = 0; j < joints; ++j) {
        for (int axis = 0; axis < 3; ++axis) {
          out += ',';
          AppendNumber(out, row[j][axis]);
        }
      }
      out += '\n';
    }
  }
  return out;
}

Status WritePositionsCsvFile(const std::string& path, const Skeleton& skeleton,
                             const Motion& motion) {
  if (motion.channel_count() != skeleton.channel_count()) {
    return MakeError(ErrorCode::kInvalidInput,
                     "CSV export: the motion does not match the skeleton");
  }
  return WriteFileAtomically(path, WritePositionsCsv(skeleton, motion));
}

}  // namespace mogra
