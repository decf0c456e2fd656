// Joint maps: which joint of one skeleton plays which joint of another, for retargeting
// (synth/clip_library.h maps every clip onto one character skeleton through them).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "body/dialects.h"
#include "core/skeleton.h"

namespace mogra {

struct JointMap {
  // The source skeletons it applies to: takes whose name starts with this, "skeleton:<id>", or
  // "dialect:<name>" for skeletons of that dialect (JointNaming::Identify).
  std::string source_skeleton;
  std::vector<std::pair<std::string, std::string>> joints;  // source joint → target joint
};

// The map between two skeletons of known dialects: every part both dialects name, from the
// source's joint to the target's (their actual names), in BodyPart order, left before right.
// source_skeleton is "dialect:<source dialect>". std::nullopt when either skeleton is of no
// dialect `naming` knows.
std::optional<JointMap> JointMapBetween(const Skeleton& source, const Skeleton& target,
                                        const JointNaming& naming = JointNaming::Builtin());

}  // namespace mogra
