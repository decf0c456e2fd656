#include "body/dialects.h"

#include <algorithm>
#include <cassert>

namespace mogra {
namespace {

constexpr std::string_view kPartNames[kBodyPartCount] = {
    "pelvis",    "spine_lower", "spine_mid",   "chest",   "neck", "neck_upper", "head",
    "hip_joint", "thigh",       "shin",        "foot",    "toe",  "clavicle",   "upper_arm",
    "forearm",   "hand",        "finger_base", "fingers", "thumb"};

// A side placeholder and the words it stands for.
struct Placeholder {
  std::string_view text, left, right;
};
constexpr Placeholder kPlaceholders[] = {
    {"{Left}", "Left", "Right"}, {"{left}", "left", "right"}, {"{L}", "L", "R"}, {"{l}", "l", "r"}};

// The placeholder in `name` and where it starts; nullptr when there is none.
const Placeholder* FindPlaceholder(std::string_view name, size_t* at, int* count) {
  const Placeholder* found = nullptr;
  *count = 0;
  for (const Placeholder& p : kPlaceholders) {
    for (size_t pos = name.find(p.text); pos != std::string_view::npos;
         pos = name.find(p.text, pos + 1)) {
      found = &p;
      *at = pos;
      ++*count;
    }
  }
  return found;
}

std::string Expand(std::string_view name, Side side) {
  size_t at = 0;
  int count = 0;
  const Placeholder* p = FindPlaceholder(name, &at, &count);
  if (!p || side == Side::kNone) return std::string(name);
  std::string out(name.substr(0, at));
  out += side == Side::kLeft ? p->left : p->right;
  out += name.substr(at + p->text.size());
  return out;
}

Error Invalid(const JointDialect& dialect, const std::string& what) {
  return MakeError(ErrorCode::kInvalidInput, "joint dialect '" + dialect.name + "': " + what);
}

// The dialect table (see dialects.h). Trunk and limb parts only where every rig of the dialect
// has them: fingers vary between Mixamo characters, spine links between Biped rigs.
std::vector<JointDialect> BuiltinDialects() {
  using enum BodyPart;
  return {
      {"cmu",
       {},
       {{kPelvis, "Hips"},
        {kSpineLower, "LowerBack"},
        {kSpineMid, "Spine"},
        {kChest, "Spine1"},
        {kNeck, "Neck"},
        {kNeckUpper, "Neck1"},
        {kHead, "Head"},
        {kHipJoint, "{L}HipJoint"},
        {kThigh, "{Left}UpLeg"},
        {kShin, "{Left}Leg"},
        {kFoot, "{Left}Foot"},
        {kToe, "{Left}ToeBase"},
        {kClavicle, "{Left}Shoulder"},
        {kUpperArm, "{Left}Arm"},
        {kForearm, "{Left}ForeArm"},
        {kHand, "{Left}Hand"},
        {kFingerBase, "{Left}FingerBase"},
        {kFingers, "{Left}HandIndex1"},
        {kThumb, "{L}Thumb"}}},
      {"cmu-3dsmax",
       {},
       {{kPelvis, "Hips"},
        {kSpineLower, "lowerback"},
        {kSpineMid, "Chest"},
        {kChest, "Chest2"},
        {kNeck, "lowerneck"},
        {kNeckUpper, "Neck"},
        {kHead, "Head"},
        {kHipJoint, "{L}HipJoint"},
        {kThigh, "{Left}Hip"},
        {kShin, "{Left}Knee"},
        {kFoot, "{Left}Ankle"},
        {kToe, "{Left}Toe"},
        {kClavicle, "{Left}Collar"},
        {kUpperArm, "{Left}Shoulder"},
        {kForearm, "{Left}Elbow"},
        {kHand, "{Left}Wrist"},
        {kFingerBase, "{l}hand"},
        {kFingers, "{L}Fingers"},
        {kThumb, "{L}Thumb"}}},
      {"bandai-namco",
       {},
       {{kPelvis, "Hips"},
        {kSpineMid, "Spine"},
        {kChest, "Chest"},
        {kNeck, "Neck"},
        {kHead, "Head"},
        {kThigh, "UpperLeg_{L}"},
        {kShin, "LowerLeg_{L}"},
        {kFoot, "Foot_{L}"},
        {kToe, "Toes_{L}"},
        {kClavicle, "Shoulder_{L}"},
        {kUpperArm, "UpperArm_{L}"},
        {kForearm, "LowerArm_{L}"},
        {kHand, "Hand_{L}"}}},
      {"biovision",
       {},
       {{kPelvis, "Hips"},
        {kSpineMid, "Chest"},
        {kChest, "Chest2"},
        {kNeck, "Neck"},
        {kHead, "Head"},
        {kThigh, "{Left}Hip"},
        {kShin, "{Left}Knee"},
        {kFoot, "{Left}Ankle"},
        {kClavicle, "{Left}Collar"},
        {kUpperArm, "{Left}Shoulder"},
        {kForearm, "{Left}Elbow"},
        {kHand, "{Left}Wrist"}}},
      {"mixamo",
       {},
       {{kPelvis, "Hips"},
        {kSpineLower, "Spine"},
        {kSpineMid, "Spine1"},
        {kChest, "Spine2"},
        {kNeck, "Neck"},
        {kHead, "Head"},
        {kThigh, "{Left}UpLeg"},
        {kShin, "{Left}Leg"},
        {kFoot, "{Left}Foot"},
        {kToe, "{Left}ToeBase"},
        {kClavicle, "{Left}Shoulder"},
        {kUpperArm, "{Left}Arm"},
        {kForearm, "{Left}ForeArm"},
        {kHand, "{Left}Hand"}}},
      {"unreal",
       {},
       {{kPelvis, "pelvis"},
        {kSpineLower, "spine_01"},
        {kSpineMid, "spine_02"},
        {kChest, "spine_03"},
        {kNeck, "neck_01"},
        {kHead, "head"},
        {kThigh, "thigh_{l}"},
        {kShin, "calf_{l}"},
        {kFoot, "foot_{l}"},
        {kToe, "ball_{l}"},
        {kClavicle, "clavicle_{l}"},
        {kUpperArm, "upperarm_{l}"},
        {kForearm, "lowerarm_{l}"},
        {kHand, "hand_{l}"}}},
      {"daz-genesis",
       {},
       {{kPelvis, "pelvis"},
        {kSpineLower, "abdomenLower"},
        {kSpineMid, "abdomenUpper"},
        {kChest, "chestUpper"},
        {kNeck, "neckLower"},
        {kNeckUpper, "neckUpper"},
        {kHead, "head"},
        {kThigh, "{l}ThighBend"},
        {kShin, "{l}Shin"},
        {kFoot, "{l}Foot"},
        {kToe, "{l}Toe"},
        {kClavicle, "{l}Collar"},
        {kUpperArm, "{l}ShldrBend"},
        {kForearm, "{l}ForearmBend"},
        {kHand, "{l}Hand"}}},
      {"3dsmax-biped",
       {"Bip01 ", "Bip001 "},
       {{kPelvis, "Pelvis"},
        {kSpineLower, "Spine"},
        {kNeck, "Neck"},
        {kHead, "Head"},
        {kThigh, "{L} Thigh"},
        {kShin, "{L} Calf"},
        {kFoot, "{L} Foot"},
        {kToe, "{L} Toe0"},
        {kClavicle, "{L} Clavicle"},
        {kUpperArm, "{L} UpperArm"},
        {kForearm, "{L} Forearm"},
        {kHand, "{L} Hand"}}},
  };
}

}  // namespace

std::string_view BodyPartName(BodyPart part) {
  return kPartNames[static_cast<size_t>(part)];
}

std::string ExpandDialectName(const JointDialect& dialect, std::string_view name, Side side) {
  const std::string expanded = Expand(name, side);
  return dialect.prefixes.empty() ? expanded : dialect.prefixes.front() + expanded;
}

const JointNaming& JointNaming::Builtin() {
  static const JointNaming kNaming = [] {
    JointNaming built;
    for (const JointDialect& dialect : BuiltinDialects()) {
      [[maybe_unused]] const Status added = built.Add(dialect);
      assert(added.ok());
    }
    return built;
  }();
  return kNaming;
}

Status JointNaming::Add(const JointDialect& dialect) {
  if (dialect.name.empty()) return Invalid(dialect, "the dialect has no name");
  if (Find(dialect.name)) return Invalid(dialect, "a dialect of that name exists");
  std::vector<Slot> slots;
  std::vector<bool> named(kBodyPartCount, false);
  for (const auto& [part, name] : dialect.joints) {
    if (static_cast<size_t>(part) >= kBodyPartCount) return Invalid(dialect, "unknown part");
    const std::string what = "part " + std::string(BodyPartName(part)) + " ('" + name + "')";
    if (named[static_cast<size_t>(part)]) return Invalid(dialect, what + " is named twice");
    named[static_cast<size_t>(part)] = true;
    size_t at = 0;
    int placeholders = 0;
    FindPlaceholder(name, &at, &placeholders);
    if (IsSided(part) && placeholders != 1) {
      return Invalid(dialect, what + " needs one side placeholder ({Left}, {left}, {L} or {l})");
    }
    if (!IsSided(part) && placeholders != 0) {
      return Invalid(dialect, what + " has one joint and takes no side placeholder");
    }
    for (Side side :
         IsSided(part) ? std::vector{Side::kLeft, Side::kRight} : std::vector{Side::kNone}) {
      Slot slot{part, side, {}};
      const std::string expanded = Expand(name, side);
      if (JointNameCore(expanded).empty()) return Invalid(dialect, what + " is empty");
      for (const std::string& prefix : dialect.prefixes) {
        slot.cores.push_back(JointNameCore(prefix + expanded));
      }
      if (dialect.prefixes.empty()) slot.cores.push_back(JointNameCore(expanded));
      for (const Slot& other : slots) {
        if (other.cores == slot.cores) {
          return Invalid(dialect, what + " names the same joint as part " +
                                      std::string(BodyPartName(other.part)));
        }
      }
      slots.push_back(std::move(slot));
    }
  }
  if (slots.empty()) return Invalid(dialect, "the dialect names no joint");
  dialects_.push_back(dialect);
  slots_.push_back(std::move(slots));
  return Status::Ok();
}

const JointDialect* JointNaming::Find(std::string_view name) const {
  for (const JointDialect& dialect : dialects_) {
    if (dialect.name == name) return &dialect;
  }
  return nullptr;
}

std::optional<DialectMatch> JointNaming::Identify(const Skeleton& skeleton) const {
  std::vector<std::string> cores(skeleton.joint_count());
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) cores[j] = JointNameCore(skeleton.name(j));
  std::optional<DialectMatch> best;
  size_t best_slots = 0;
  for (size_t d = 0; d < dialects_.size(); ++d) {
    if (slots_[d].size() <= best_slots) continue;
    DialectMatch match;
    match.dialect = d;
    match.left.fill(-1);
    match.right.fill(-1);
    bool complete = true;
    for (const Slot& slot : slots_[d]) {
      // The first joint (nearest the root) of any of the slot's spellings.
      const auto it = std::find_if(cores.begin(), cores.end(), [&](const std::string& core) {
        return std::find(slot.cores.begin(), slot.cores.end(), core) != slot.cores.end();
      });
      if (it == cores.end()) {
        complete = false;
        break;
      }
      (slot.side == Side::kRight ? match.right : match.left)[static_cast<size_t>(slot.part)] =
          static_cast<int32_t>(it - cores.begin());
    }
    if (!complete) continue;
    best = match;
    best_slots = slots_[d].size();
  }
  return best;
}

}  // namespace mogra
