// Take: one performer's capture, built and ready for storage, FK and export.
#pragma once

#include <string>
#include <vector>

#include "core/motion.h"
#include "core/skeleton.h"
#include "core/units.h"

namespace mogra {

struct Take {
  std::string name;          // e.g. the file stem, with "#Root" appended for multi-root files
  std::string root_name;     // the ROOT joint's name in the source file
  uint32_t source_root = 0;  // which ROOT of the source file (0 for single-root files)
  Skeleton skeleton;         // metres
  Motion motion;             // positions in metres, rotations in degrees
  UnitDetection units;       // how file units were turned into metres
  // What a lenient import accepted in the source file ("walk.bvh:3075:1: …"), kept in the
  // catalog with the take; empty for a file read strictly.
  std::vector<std::string> warnings;
};

}  // namespace mogra
