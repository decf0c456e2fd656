// Takes of the sample corpus as the importer builds them (units detected, metres), and the same
// take moved and turned (for the invariance tests of features).
#pragma once

#include <filesystem>
#include <string>

#include <glm/vec3.hpp>

#include "core/result.h"
#include "core/take.h"

namespace mogra::test {

// The first take of a BVH file, built as the importer does (units detected, metres).
Result<Take> LoadTake(const std::filesystem::path& path);

// A sample file by its path relative to SamplesDir() ("bandai1/dataset-1_walk_normal_001.bvh").
std::filesystem::path SamplePath(const std::string& relative);

// The take under a new root joint "World" that turns it by `yaw_degrees` about +Y and moves it
// by `shift`. A new root works for every skeleton: Bandai Namco's moving joint is Hips under a
// still joint_Root, and composing a yaw into a root's own Euler channels would need a
// decomposition per channel order.
Take MovedAndTurned(const Take& take, glm::vec3 shift, float yaw_degrees);

}  // namespace mogra::test

// Loads sample `relative` into `var` (a Result<Take>); skips the test when the file is missing.
#define MOGRA_LOAD_SAMPLE_OR_SKIP(var, relative)                                    \
  auto var = ::mogra::test::LoadTake(::mogra::test::SamplePath(relative));          \
  if (!var.ok() && !std::filesystem::exists(::mogra::test::SamplePath(relative))) { \
    GTEST_SKIP() << "sample missing: " << (relative);                               \
  }                                                                                 \
  ASSERT_TRUE(var.ok()) << var.error().message
