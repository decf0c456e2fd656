// The take of test::TinyBvh(frames), shared by the writer tests.
#pragma once

#include <gtest/gtest.h>

#include "core/take.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "tests/support/test_support.h"

namespace mogra::test {

// Hips (positions + rotations) with two legs and a chest/head chain, in centimetres, so the
// built take is in metres. An empty Take (after a test failure) when the text does not parse.
inline Take TinyTake(int frames = 3) {
  auto raw = ParseBvh(TinyBvh(frames), "tiny.bvh");
  EXPECT_TRUE(raw.ok()) << raw.error().message;
  if (!raw.ok()) return Take{};
  auto takes = BuildTakes(*raw, "tiny");
  EXPECT_TRUE(takes.ok()) << takes.error().message;
  return takes.ok() ? takes->front() : Take{};
}

}  // namespace mogra::test
