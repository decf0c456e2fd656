// Agreement between two label tracks: kappa, boundaries and disagreements against values worked
// out by hand on small synthetic tracks (annotate/agreement.h states the definitions).
#include "annotate/agreement.h"

#include <gtest/gtest.h>

namespace mogra {
namespace {

LabelledSpan Span(uint32_t first, uint32_t end, const char* symbol, bool confirmed = true) {
  return LabelledSpan{first, end, symbol, confirmed};
}

TakeTracks Take(int64_t id, uint32_t frames, std::vector<LabelledSpan> a,
                std::vector<LabelledSpan> b) {
  return TakeTracks{id, frames, std::move(a), std::move(b)};
}

const CategoryAgreement& Category(const AgreementReport& report, const std::string& symbol) {
  for (const CategoryAgreement& c : report.categories) {
    if (c.symbol == symbol) return c;
  }
  static const CategoryAgreement kNone;
  ADD_FAILURE() << "no category " << symbol;
  return kNone;
}

// 10 frames. A: walk [0,6) run [6,10); B: walk [0,4) run [4,10).
// n = 10, agreed = 8, A walk 6 run 4, B walk 4 run 6: sum n_k m_k = 24 + 24 = 48,
// kappa = (10·8 − 48) / (100 − 48) = 32/52.
TEST(Agreement, KappaOfTwoSymbolsByHand) {
  const AgreementReport r = ComputeAgreement({Take(1, 10, {Span(0, 6, "walk"), Span(6, 10, "run")},
                                                   {Span(0, 4, "walk"), Span(4, 10, "run")})});
  EXPECT_EQ(r.frames, 10u);
  EXPECT_EQ(r.agreed_frames, 8u);
  ASSERT_TRUE(r.overall.kappa);
  EXPECT_NEAR(*r.overall.kappa, 32.0 / 52.0, 1e-12);
  EXPECT_NEAR(r.overall.observed, 0.8, 1e-12);
  EXPECT_NEAR(r.overall.chance, 0.48, 1e-12);
  // Categories: unlabelled first, then by name.
  ASSERT_EQ(r.categories.size(), 3u);
  EXPECT_EQ(r.categories[0].symbol, "");
  EXPECT_EQ(r.categories[1].symbol, "run");
  EXPECT_EQ(r.categories[2].symbol, "walk");
  const CategoryAgreement& walk = Category(r, "walk");
  EXPECT_EQ(walk.frames_a, 6u);
  EXPECT_EQ(walk.frames_b, 4u);
  EXPECT_EQ(walk.frames_both, 4u);
  // walk against not-walk: agreed 4 + 4, products 6·4 + 4·6: the same 32/52.
  ASSERT_TRUE(walk.kappa.kappa);
  EXPECT_NEAR(*walk.kappa.kappa, 32.0 / 52.0, 1e-12);
  // Nobody left a frame unlabelled: "unlabelled against the rest" is one category for both.
  EXPECT_FALSE(Category(r, "").kappa.kappa);
  EXPECT_NE(Category(r, "").kappa.undefined_reason.find("p_e = 1"), std::string::npos);
  // One boundary each (6 and 4; 0 and 10 are the take's own), 2 frames apart, B earlier.
  EXPECT_EQ(r.boundaries.boundaries_a, 1u);
  EXPECT_EQ(r.boundaries.boundaries_b, 1u);
  EXPECT_EQ(r.boundaries.matched, 1u);
  EXPECT_DOUBLE_EQ(*r.boundaries.mean_frames, 2.0);
  EXPECT_EQ(*r.boundaries.p90_frames, 2u);
  EXPECT_DOUBLE_EQ(*r.boundaries.mean_signed_frames, -2.0);
  ASSERT_EQ(r.disagreements.size(), 1u);
  EXPECT_EQ(r.disagreements[0].take_id, 1);
  EXPECT_EQ(r.disagreements[0].first, 4u);
  EXPECT_EQ(r.disagreements[0].end, 6u);
  EXPECT_EQ(r.disagreements[0].label_a, "walk");
  EXPECT_EQ(r.disagreements[0].label_b, "run");
  EXPECT_EQ(r.disagreement_frames, 2u);
}

// 20 frames. A: walk [0,10); B: walk [0,10) and [12,16). Unlabelled is a category:
// A walk 10 unlabelled 10, B walk 14 unlabelled 6, agreed 16: kappa = (320 − 200) / (400 − 200).
TEST(Agreement, UnlabelledFramesAreACategory) {
  const AgreementReport r = ComputeAgreement(
      {Take(3, 20, {Span(0, 10, "walk")}, {Span(0, 10, "walk"), Span(12, 16, "walk")})});
  ASSERT_TRUE(r.overall.kappa);
  EXPECT_NEAR(*r.overall.kappa, 0.6, 1e-12);
  EXPECT_EQ(Category(r, "").frames_a, 10u);
  EXPECT_EQ(Category(r, "").frames_b, 6u);
  EXPECT_EQ(Category(r, "").frames_both, 6u);
  // A's boundary 10 meets B's 10; B's 12 and 16 have no partner.
  EXPECT_EQ(r.boundaries.matched, 1u);
  EXPECT_EQ(r.boundaries.unmatched_a, 0u);
  EXPECT_EQ(r.boundaries.unmatched_b, 2u);
  EXPECT_DOUBLE_EQ(*r.boundaries.mean_frames, 0.0);
  ASSERT_EQ(r.disagreements.size(), 1u);
  EXPECT_EQ(r.disagreements[0].first, 12u);
  EXPECT_EQ(r.disagreements[0].end, 16u);
  EXPECT_EQ(r.disagreements[0].label_a, "");
  EXPECT_EQ(r.disagreements[0].label_b, "walk");
}

TEST(Agreement, IdenticalTracksAgreeFully) {
  const std::vector<LabelledSpan> clips = {Span(5, 30, "walk"), Span(30, 44, "turn"),
                                           Span(60, 90, "walk")};
  const AgreementReport r = ComputeAgreement({Take(1, 100, clips, clips)});
  ASSERT_TRUE(r.overall.kappa);
  EXPECT_DOUBLE_EQ(*r.overall.kappa, 1.0);
  for (const CategoryAgreement& c : r.categories) {
    ASSERT_TRUE(c.kappa.kappa) << c.symbol;
    EXPECT_DOUBLE_EQ(*c.kappa.kappa, 1.0) << c.symbol;
  }
  EXPECT_EQ(r.boundaries.matched, 5u);  // 5, 30, 44, 60, 90
  EXPECT_EQ(*r.boundaries.p90_frames, 0u);
  EXPECT_TRUE(r.disagreements.empty());
}

// Both give every frame "walk": chance alone agrees (p_e = 1), kappa is undefined, not NaN.
TEST(Agreement, OneCategoryEverywhereIsUndefined) {
  const AgreementReport r = ComputeAgreement(
      {Take(1, 50, {Span(0, 50, "walk")}, {Span(0, 20, "walk"), Span(20, 50, "walk")})});
  EXPECT_FALSE(r.overall.kappa);
  EXPECT_NE(r.overall.undefined_reason.find("one and the same category"), std::string::npos);
  EXPECT_DOUBLE_EQ(r.overall.observed, 1.0);
  EXPECT_FALSE(Category(r, "walk").kappa.kappa);
  // B's boundary at 20 is one A did not draw.
  EXPECT_EQ(r.boundaries.unmatched_b, 1u);
  EXPECT_FALSE(r.boundaries.mean_frames);
  EXPECT_FALSE(r.boundaries.p90_frames);
}

// A walk [0,5), B walk [5,10): no frame in common. Counts are alike (5 and 5), agreement 0:
// kappa = (0 − 50) / (100 − 50) = −1.
TEST(Agreement, ClipsThatDoNotOverlapDisagreeCompletely) {
  const AgreementReport r =
      ComputeAgreement({Take(1, 10, {Span(0, 5, "walk")}, {Span(5, 10, "walk")})});
  ASSERT_TRUE(r.overall.kappa);
  EXPECT_DOUBLE_EQ(*r.overall.kappa, -1.0);
  EXPECT_EQ(r.agreed_frames, 0u);
  ASSERT_EQ(r.disagreements.size(), 2u);
  EXPECT_EQ(r.disagreements[0].label_a, "walk");
  EXPECT_EQ(r.disagreements[0].label_b, "");
  EXPECT_EQ(r.disagreements[1].first, 5u);
  // Both boundaries are at 5: the only one each, matched exactly.
  EXPECT_EQ(r.boundaries.matched, 1u);
}

TEST(Agreement, NoTakesIsUndefined) {
  const AgreementReport r = ComputeAgreement({});
  EXPECT_EQ(r.frames, 0u);
  EXPECT_FALSE(r.overall.kappa);
  EXPECT_EQ(r.overall.undefined_reason, "no frames were compared");
  EXPECT_TRUE(r.categories.size() == 1 && !r.categories[0].kappa.kappa);
}

// Two takes pool their frames: take 1 agrees on 8 of 10 (as above), take 2 (10 frames, all run
// for both) on 10. A walk 6 run 14, B walk 4 run 16, n 20, agreed 18:
// kappa = (20·18 − (24 + 224)) / (400 − 248) = 112/152.
TEST(Agreement, TakesArePooled) {
  const AgreementReport r =
      ComputeAgreement({Take(1, 10, {Span(0, 6, "walk"), Span(6, 10, "run")},
                             {Span(0, 4, "walk"), Span(4, 10, "run")}),
                        Take(2, 10, {Span(0, 10, "run")}, {Span(0, 10, "run")})});
  EXPECT_EQ(r.takes, 2u);
  EXPECT_EQ(r.frames, 20u);
  ASSERT_TRUE(r.overall.kappa);
  EXPECT_NEAR(*r.overall.kappa, 112.0 / 152.0, 1e-12);
}

TEST(Agreement, BoundariesMatchClosestFirstWithinTheTolerance) {
  // A's boundaries 10 and 14, B's 13: 14–13 (1 frame) is matched, 10 is left over.
  AgreementOptions options;
  options.boundary_tolerance = 5;
  AgreementReport r = ComputeAgreement(
      {Take(1, 40, {Span(10, 14, "a"), Span(14, 30, "b")}, {Span(13, 30, "b")})}, options);
  // A: 10, 14, 30; B: 13, 30.
  EXPECT_EQ(r.boundaries.matched, 2u);
  EXPECT_EQ(r.boundaries.unmatched_a, 1u);
  EXPECT_DOUBLE_EQ(*r.boundaries.mean_frames, 0.5);
  EXPECT_DOUBLE_EQ(*r.boundaries.mean_signed_frames, -0.5);
  options.boundary_tolerance = 0;
  r = ComputeAgreement({Take(1, 40, {Span(10, 14, "a"), Span(14, 30, "b")}, {Span(13, 30, "b")})},
                       options);
  EXPECT_EQ(r.boundaries.matched, 1u);  // only 30
}

TEST(Agreement, NinetiethPercentileIsTheNearestRank) {
  // Chains of adjacent clips over 1100 frames: A's boundaries at 100, 200, …, 1000, B's at
  // 100 + 1, 200 + 2, …, 1000 + 10. Distances 1..10: mean 5.5, p90 = the ceil(0.9·10) = 9th.
  std::vector<LabelledSpan> a, b;
  uint32_t last_a = 0, last_b = 0;
  for (uint32_t i = 1; i <= 11; ++i) {
    const uint32_t end_a = i <= 10 ? 100 * i : 1100, end_b = i <= 10 ? 100 * i + i : 1100;
    a.push_back(Span(last_a, end_a, i % 2 ? "walk" : "run"));
    b.push_back(Span(last_b, end_b, i % 2 ? "walk" : "run"));
    last_a = end_a;
    last_b = end_b;
  }
  const AgreementReport r = ComputeAgreement({Take(1, 1100, a, b)});
  EXPECT_EQ(r.boundaries.boundaries_a, 10u);
  EXPECT_EQ(r.boundaries.matched, 10u);
  EXPECT_DOUBLE_EQ(*r.boundaries.mean_frames, 5.5);
  EXPECT_EQ(*r.boundaries.p90_frames, 9u);
  EXPECT_DOUBLE_EQ(*r.boundaries.mean_signed_frames, 5.5);
  // With a tolerance of 4, distances 5..10 find no partner.
  AgreementOptions options;
  options.boundary_tolerance = 4;
  const AgreementReport tight = ComputeAgreement({Take(1, 1100, a, b)}, options);
  EXPECT_EQ(tight.boundaries.matched, 4u);
  EXPECT_EQ(tight.boundaries.unmatched_a, 6u);
  EXPECT_EQ(tight.boundaries.unmatched_b, 6u);
  EXPECT_EQ(*tight.boundaries.p90_frames, 4u);
  // Ten disagreement runs, one after each of A's boundaries: 1 + 2 + … + 10 frames.
  EXPECT_EQ(r.disagreements.size(), 10u);
  EXPECT_EQ(r.disagreement_frames, 55u);
}

TEST(Agreement, OverlappingClipsOfOneTrackGiveTheLaterOrConfirmedLabel) {
  // A: walk [0,6) proposed, run [4,10) confirmed → walk 0-3, run 4-9; two frames overlap.
  const AgreementReport r =
      ComputeAgreement({Take(1, 10, {Span(0, 6, "walk", false), Span(4, 10, "run")},
                             {Span(0, 4, "walk"), Span(4, 10, "run")})});
  EXPECT_EQ(r.overlap_frames_a, 2u);
  EXPECT_EQ(r.overlap_frames_b, 0u);
  ASSERT_TRUE(r.overall.kappa);
  EXPECT_DOUBLE_EQ(*r.overall.kappa, 1.0);
  // A confirmed clip holds its frames even under a later-starting proposal.
  const AgreementReport confirmed_first =
      ComputeAgreement({Take(1, 10, {Span(0, 6, "walk"), Span(4, 10, "run", false)},
                             {Span(0, 6, "walk"), Span(6, 10, "run")})});
  EXPECT_DOUBLE_EQ(*confirmed_first.overall.kappa, 1.0);
}

TEST(Agreement, ShortDisagreementsAreCountedButNotListed) {
  AgreementOptions options;
  options.min_disagreement_frames = 3;
  const AgreementReport r =
      ComputeAgreement({Take(1, 30, {Span(0, 10, "walk"), Span(10, 30, "run")},
                             {Span(0, 12, "walk"), Span(12, 20, "run"), Span(20, 30, "turn")})},
                       options);
  // [10,12): run vs walk, 2 frames (unlisted); [20,30): run vs turn, 10 frames.
  ASSERT_EQ(r.disagreements.size(), 1u);
  EXPECT_EQ(r.disagreements[0].first, 20u);
  EXPECT_EQ(r.unlisted_disagreements, 1u);
  EXPECT_EQ(r.disagreement_frames, 12u);
}

TEST(Agreement, CohensKappaFromCounts) {
  // The textbook 2×2 example: 50 items, agreed 35 (20 yes-yes, 15 no-no); A yes 25, B yes 30:
  // p_e = (25·30 + 25·20) / 2500 = 0.5, p_o = 0.7, kappa = 0.4.
  const Kappa k = CohensKappa(50, 35, 25 * 30 + 25 * 20);
  ASSERT_TRUE(k.kappa);
  EXPECT_NEAR(*k.kappa, 0.4, 1e-12);
  EXPECT_NEAR(k.chance, 0.5, 1e-12);
}

}  // namespace
}  // namespace mogra
