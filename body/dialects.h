// Skeleton dialects: what each exporter calls the parts of a human body.
//
// A dialect names the joints of the parts it has (BodyPart), once per part: a sided part's name
// holds a side placeholder, "{Left}" (Left/Right), "{left}", "{L}" (L/R) or "{l}", so
// "{Left}UpLeg" names LeftUpLeg and RightUpLeg, "UpperLeg_{L}" UpperLeg_L and UpperLeg_R. A
// dialect may add prefixes that precede every name in its rigs ("Bip01 " for 3ds Max Biped).
// Names compare through JointNameCore (body/joint_names.h): case, separators and namespaces
// ("mixamorig:") do not matter.
//
// This table is where a new dialect is taught, once: the body finders (FindFootJoints,
// FindKeyJoints, FindBodyJoints in body/body_joints.h) take the legs, hands and head of a
// skeleton of a known dialect from it, so contacts, segmenters, label features, boundary
// features and synthesis pick the dialect up; JointMapBetween (body/joint_maps.h) retargets
// between any two known dialects part by part. Skeletons of unknown dialects still go through
// the finders' generic name rules and their hierarchy fallback.
//
// Built in (JointNaming::Builtin()):
//
//   dialect        source                                 example names
//   cmu            CMU MotionBuilder-friendly BVH (31)    LeftUpLeg  LeftFoot   LeftToeBase
//   cmu-3dsmax     CMU 3dsMax-friendly BVH (31)           LeftHip    LeftAnkle  LeftToe
//   bandai-namco   Bandai Namco Research Motion (22)      UpperLeg_L Foot_L     Toes_L
//   biovision      Biovision BVH, MocapBank (19)          LeftHip    LeftAnkle  (no toe)
//   mixamo         Mixamo (mixamorig:)                    LeftUpLeg  LeftFoot   LeftToeBase
//   unreal         Unreal Engine mannequin                thigh_l    foot_l     ball_l
//   daz-genesis    DAZ Studio Genesis 3 and 8             lThighBend lFoot      lToe
//   3dsmax-biped   3ds Max Biped / Character Studio       Bip01 L Thigh  Bip01 L Foot  Bip01 L Toe0
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "body/joint_names.h"
#include "core/result.h"
#include "core/skeleton.h"

namespace mogra {

// The parts a dialect may name. The spine and neck parts follow CMU's five-joint trunk; a dialect
// with fewer trunk joints names the ones it has.
enum class BodyPart : uint8_t {
  // One joint each.
  kPelvis,      // the hips joint that carries the legs' root (CMU Hips, Unreal pelvis)
  kSpineLower,  // CMU LowerBack
  kSpineMid,    // CMU Spine
  kChest,       // CMU Spine1
  kNeck,        // CMU Neck
  kNeckUpper,   // CMU Neck1
  kHead,
  // One joint per side.
  kHipJoint,    // a joint between the pelvis and the thigh (CMU LHipJoint), usually zero length
  kThigh,       // the thigh's root: the hip joint proper (LeftUpLeg)
  kShin,        // the knee (LeftLeg)
  kFoot,        // the ankle (LeftFoot)
  kToe,         // the ball of the foot (LeftToeBase)
  kClavicle,    // LeftShoulder in CMU, LeftCollar in Biovision
  kUpperArm,    // the shoulder joint proper (LeftArm)
  kForearm,     // the elbow (LeftForeArm)
  kHand,        // the wrist (LeftHand)
  kFingerBase,  // CMU LeftFingerBase
  kFingers,     // CMU LeftHandIndex1
  kThumb,       // CMU LThumb
};
inline constexpr size_t kBodyPartCount = 19;
inline constexpr BodyPart kFirstSidedPart = BodyPart::kHipJoint;
inline bool IsSided(BodyPart part) {
  return part >= kFirstSidedPart;
}
// "pelvis", "spine_lower", …, "thumb": for messages and tests.
std::string_view BodyPartName(BodyPart part);

// The editable form of a dialect (JointNaming::Add checks and compiles it).
struct JointDialect {
  std::string name;  // "cmu", "unreal", … unique within a JointNaming
  // Each rig of the dialect writes one of these before every name ("Bip01 "); may be empty.
  std::vector<std::string> prefixes;
  std::vector<std::pair<BodyPart, std::string>> joints;  // at most one name per part
};

// A dialect's name of `part` on `side` as a rig writes it: placeholder expanded, the first
// prefix prepended ("{L} Thigh" with prefix "Bip01 " → "Bip01 R Thigh" for kRight). `name` is
// a JointDialect joint name; `side` is kNone for a part with one joint.
std::string ExpandDialectName(const JointDialect& dialect, std::string_view name, Side side);

// Which joint of a skeleton is each part of a dialect's.
struct DialectMatch {
  size_t dialect = 0;  // index into JointNaming::dialects()
  // Per part: the joint on the left (or the single joint of an unsided part) and on the right;
  // -1 where the dialect does not name the part.
  std::array<int32_t, kBodyPartCount> left{}, right{};
  int32_t joint(BodyPart part, Side side = Side::kNone) const {
    return (side == Side::kRight ? right : left)[static_cast<size_t>(part)];
  }
};

// The dialects the body finders know. Immutable once built; Builtin() is the table above and
// what every finder uses unless given another.
class JointNaming {
 public:
  JointNaming() = default;  // no dialect: the finders fall back to their generic rules
  static const JointNaming& Builtin();

  // Checks and adds a dialect. Fails (kInvalidInput) on an empty or repeated dialect name, a
  // part named twice, an empty name, a sided part's name without exactly one side placeholder or
  // an unsided part's name with one, or two parts whose names compare equal.
  Status Add(const JointDialect& dialect);

  std::span<const JointDialect> dialects() const { return dialects_; }
  // The dialect of this name, or nullptr.
  const JointDialect* Find(std::string_view name) const;

  // The dialect of `skeleton`: among the dialects all of whose joints the skeleton has (by
  // JointNameCore, any of the dialect's prefixes), the one naming the most joints (the first
  // added on a tie). std::nullopt when none applies.
  std::optional<DialectMatch> Identify(const Skeleton& skeleton) const;

 private:
  struct Slot {
    BodyPart part;
    Side side;
    std::vector<std::string> cores;  // JointNameCore of every prefixed spelling
  };
  std::vector<JointDialect> dialects_;
  std::vector<std::vector<Slot>> slots_;  // per dialect
};

}  // namespace mogra
