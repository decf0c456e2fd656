// Sanity on real data: for consecutive clips of one take (A = [a, b) directly followed by
// B = [b, c) in the capture), cost(A → B) ranks in the top 1% of all candidates B'. The
// database is built from the sample corpus with the mogra binary, as scripts/demo.sh does.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "synth/transition_index.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

TEST(RealDataTransitions, ConsecutiveClipsRankInTheTopPercent) {
  if (test::SampleBvhFiles().empty()) GTEST_SKIP() << "no sample corpus";
  test::TempDir dir;
  const std::string db = (dir / "corpus.mogra").string();
  const std::string mogra = test::MograBinary();
  ASSERT_EQ(std::system((mogra + " init " + db + " > /dev/null").c_str()), 0);
  ASSERT_EQ(std::system(
                (mogra + " --db " + db + " import " + test::SamplesDir().string() + " > /dev/null")
                    .c_str()),
            0);
  // Takes without legs are reported (exit 1) and left out.
  std::system(
      (mogra + " --db " + db + " segment --all --method contacts > /dev/null 2>&1").c_str());
  auto library = Library::Open(db);
  ASSERT_TRUE(library.ok()) << library.error().message;
  auto set = CollectBoundaries(*library);
  ASSERT_TRUE(set.ok()) << set.error().message;
  ASSERT_GE(set->clips.size(), 500u);
  auto index = TransitionIndex::Build(std::move(*set));
  ASSERT_TRUE(index.ok()) << index.error().message;
  const size_t n = index->size();
  const size_t top = (n + 99) / 100;
  size_t pairs = 0, ranked_first = 0;
  std::vector<Transition> first(1);
  TransitionScratch scratch;
  for (uint32_t a = 0; a < n; ++a) {
    for (uint32_t b = 0; b < n; ++b) {
      const BoundaryClip &ca = index->clip(a), &cb = index->clip(b);
      if (ca.take_id != cb.take_id || ca.end != cb.first) continue;
      ++pairs;
      const float cost = index->Cost(a, b);
      size_t better = 0;
      for (uint32_t o = 0; o < n; ++o) better += index->Cost(a, o) < cost;
      EXPECT_LT(better, top) << "clip:" << ca.clip_id << " -> clip:" << cb.clip_id << " cost "
                             << cost;
      // The query path (the chosen search, B's symbol) ranks the captured successor first: no
      // candidate of that symbol costs less.
      auto n_found = index->NextOfRow(a, int32_t(cb.symbol), first, scratch);
      ASSERT_TRUE(n_found.ok() && *n_found == 1);
      EXPECT_LE(cost, first[0].cost) << "clip:" << ca.clip_id << " -> clip:" << cb.clip_id;
      ranked_first += better == 0;
    }
  }
  EXPECT_GE(pairs, 500u);
  EXPECT_EQ(ranked_first, pairs);  // 962 of 962 on the corpus (docs/benchmarks.md)
}

}  // namespace
}  // namespace mogra
