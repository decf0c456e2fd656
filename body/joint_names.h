// The joint-name normaliser: every comparison of joint names by meaning (the body finders, the
// dialect tables, retargeting maps between dialects) goes through these two functions, so that
// "mixamorig:LeftUpLeg", "Left_Up_Leg" and "leftupleg" are one name everywhere.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace mogra {

enum class Side : uint8_t { kNone, kLeft, kRight };

// A joint name reduced to what identifies it: ASCII lower case, without a namespace prefix (up
// to the last ':' or '|', as Mixamo's "mixamorig:" and Blender's "Armature|" write them) and
// without the separators '_', '.', '-' and ' '. "Bip01 L Thigh" → "bip01lthigh",
// "hand.L" → "handl".
std::string JointNameCore(std::string_view name);

// The side of a name core made of exactly `part` and a side word before or after it: "left",
// "right", "l" or "r" ("leftupleg", "uplegleft", "lfoot", "handr" for part "upleg", "foot",
// "hand"). kNone for any other core: "lefthandindex1" is a finger, not part "hand", and "hand"
// alone has no side. `core` is a JointNameCore; `part` is lower case without separators.
Side SideOfPart(std::string_view core, std::string_view part);

}  // namespace mogra
