#include "importers/bvh_import.h"

#include <cstdio>

namespace mogra {
namespace {

// Copies one skeleton's columns out of the interleaved frame lines.
std::vector<float> SliceColumns(const RawBvh& raw, uint32_t first, uint32_t count) {
  std::vector<float> values(static_cast<size_t>(raw.frame_count) * count);
  const float* in = raw.values.data() + first;
  float* out = values.data();
  for (uint32_t f = 0; f < raw.frame_count; ++f, in += raw.channel_count, out += count) {
    std::copy(in, in + count, out);
  }
  return values;
}

void ScalePositions(const Skeleton& skeleton, double metres_per_unit, std::vector<float>& values) {
  std::vector<uint32_t> position_columns;
  for (uint32_t c = 0; c < skeleton.channel_count(); ++c) {
    if (IsPosition(skeleton.ChannelTypeAt(c))) position_columns.push_back(c);
  }
  const size_t stride = skeleton.channel_count();
  for (size_t row = 0; row < values.size(); row += stride) {
    for (uint32_t c : position_columns) {
      values[row + c] = static_cast<float>(values[row + c] * metres_per_unit);
    }
  }
}

std::string OverrideMethod(double metres_per_unit) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "set by --scale (%.9g m per unit)", metres_per_unit);
  return buffer;
}

}  // namespace

Result<std::vector<Take>> BuildTakes(const RawBvh& raw, std::string_view stem,
                                     const BvhImportOptions& options) {
  RawBvh copy = raw;
  return BuildTakes(std::move(copy), stem, options);
}

Result<std::vector<Take>> BuildTakes(RawBvh&& raw, std::string_view stem,
                                     const BvhImportOptions& options) {
  std::vector<Take> takes;
  takes.reserve(raw.skeletons.size());
  for (size_t i = 0; i < raw.skeletons.size(); ++i) {
    const RawSkeleton& raw_skeleton = raw.skeletons[i];
    auto in_file_units = Skeleton::Build(raw_skeleton, 1.0);
    if (!in_file_units) return in_file_units.error();
    const uint32_t channels = in_file_units->channel_count();
    // A single-root file owns every column: take its array as it is.
    std::vector<float> values = raw.skeletons.size() == 1
                                    ? std::move(raw.values)
                                    : SliceColumns(raw, raw.first_column[i], channels);

    UnitDetection units;
    if (options.metres_per_unit) {
      units.metres_per_unit = *options.metres_per_unit;
      units.unit = std::string(LengthUnitName(units.metres_per_unit));
      units.method = OverrideMethod(units.metres_per_unit);
    } else {
      Motion raw_motion(raw.frame_count, channels, raw.frame_time, std::move(values));
      units = DetectUnit(*in_file_units, raw_motion);
      values = std::move(raw_motion).ReleaseValues();
    }

    auto skeleton = Skeleton::Build(raw_skeleton, units.metres_per_unit);
    if (!skeleton) return skeleton.error();
    ScalePositions(*skeleton, units.metres_per_unit, values);

    Take take;
    take.root_name = raw_skeleton.joints.front().name;
    take.source_root = static_cast<uint32_t>(i);
    take.name = std::string(stem);
    if (raw.skeletons.size() > 1) {  // one take per performer: "stem#Root"
      take.name += '#';
      take.name += take.root_name;
    }
    take.skeleton = std::move(*skeleton);
    take.motion = Motion(raw.frame_count, channels, raw.frame_time, std::move(values));
    take.units = std::move(units);
    for (const BvhWarning& w : raw.warnings) take.warnings.push_back(w.message);
    takes.push_back(std::move(take));
  }
  return takes;
}

}  // namespace mogra
