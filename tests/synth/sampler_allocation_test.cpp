// The sampler's steps allocate nothing once their buffers have grown: this binary replaces the
// global operator new with a counting one (tests/support/allocation_counter) and runs every move
// type (Q_I, Q_S, Q_P) on two characters that read each other (a marking defender, a synch,
// collisions), with seams from an index. The count is exact and deterministic (fixed seed), not a
// timing.
#include <gtest/gtest.h>

#include <cstdio>

#include "synth/sampler.h"
#include "tests/support/allocation_counter.h"
#include "tests/synth/tiny_library.h"

namespace mogra {
namespace {

class SamplerAllocation : public ::testing::Test {
 protected:
  void SetUp() override {
    tracks_ = ComputeClipTracks(library_).value();
    weights_.w_effort = 2.0f;
    weights_.position = 3.0f;
    weights_.w_smooth = 0.5f;
    weights_.collision_step = 1;
    options_.max_actions = 8;
    options_.candidates = 1;
  }
  // Steps of every kind, in the proportions of the sampler's loops (one Q_S and one Q_P per
  // `inner` Q_I); returns the moves accepted.
  uint64_t Run(Chain& chain, uint32_t outer, uint32_t inner) {
    uint64_t accepted = 0;
    for (uint32_t i = 0; i < outer; ++i) {
      accepted += chain.SubtreeStep();
      accepted += chain.ProductionStep();
      for (uint32_t j = 0; j < inner; ++j) accepted += chain.ClipStep();
    }
    return accepted;
  }

  Grammar grammar_ = test::TinyGrammar();
  ClipLibrary library_ = test::TinyLibrary(grammar_);
  TransitionIndex index_ = test::RandomBoundaryIndex(library_, 3);
  ClipTracks tracks_;
  SynthesisWeights weights_;
  SamplerOptions options_;
  SynthesisProblem problem_ = test::TinyDuelProblem();
};

TEST_F(SamplerAllocation, StepsAllocateNothingOnceWarm) {
  // Hot enough that structure moves are accepted often: the scenes' energies differ by tens.
  Chain chain(problem_, grammar_, library_, tracks_, &index_, weights_, options_, 7, 40.0);
  auto start = InitialScene(problem_, grammar_, library_, chain.evaluator(), options_);
  ASSERT_TRUE(start.ok()) << start.error().message;
  chain.Reset(start.value());
  Run(chain, 2000, 10);  // the buffers grow to the largest scene the chain visits
  const uint64_t before = test::AllocationCount();
  const uint64_t accepted = Run(chain, 2000, 10);
  const uint64_t allocations = test::AllocationCount() - before;
  EXPECT_EQ(allocations, 0u) << "over 2,000 Q_S, 2,000 Q_P and 20,000 Q_I steps";
  // The chain kept moving, structure included: the count covers accepted moves, not only
  // rejections.
  EXPECT_GT(accepted, 2000u);
  EXPECT_GT(chain.stats().subtree.accepted, 100u);
  EXPECT_GT(chain.stats().production.accepted, 100u);
  std::printf("accepted: Q_S %llu, Q_P %llu, Q_I %llu\n",
              static_cast<unsigned long long>(chain.stats().subtree.accepted),
              static_cast<unsigned long long>(chain.stats().production.accepted),
              static_cast<unsigned long long>(chain.stats().clip.accepted));
}

// The counter does count: a step that reallocates is seen (a chain's first steps grow its
// buffers from empty).
TEST_F(SamplerAllocation, TheCounterSeesTheFirstSteps) {
  Chain chain(problem_, grammar_, library_, tracks_, &index_, weights_, options_, 7, 1.0);
  auto start = InitialScene(problem_, grammar_, library_, chain.evaluator(), options_);
  ASSERT_TRUE(start.ok());
  const uint64_t before = test::AllocationCount();
  chain.Reset(start.value());
  Run(chain, 5, 10);
  EXPECT_GT(test::AllocationCount() - before, 0u);
}

}  // namespace
}  // namespace mogra
