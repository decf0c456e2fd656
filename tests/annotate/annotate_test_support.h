// Helpers for the annotate tests: loading sample takes in metres.
#pragma once

#include <filesystem>
#include <string>

#include "core/result.h"
#include "core/take.h"

namespace mogra::test {

// The first take of a BVH file, built as the importer does (units detected, metres).
Result<Take> LoadTake(const std::filesystem::path& path);

// A sample file by its path relative to SamplesDir() ("bandai1/dataset-1_walk_normal_001.bvh").
std::filesystem::path SamplePath(const std::string& relative);

}  // namespace mogra::test
