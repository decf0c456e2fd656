// Foot contacts: hysteresis, minimum durations and gap filling on hand-made signals, and the
// steps of two real walks, counted by a person from the foot signals and written down here.
#include "body/contacts.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "tests/support/sample_takes.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

constexpr double kDt = 1.0 / 30.0;

// A foot on the floor (height 0) whose speed follows `speed`; the other foot is always up.
FootSignals Foot(std::vector<float> speed, float height = 0.0f) {
  FootSignals s;
  s.height.assign(speed.size(), height);
  s.ground_position.assign(speed.size(), glm::vec2(0.0f));
  s.speed = std::move(speed);
  return s;
}

TEST(Contacts, HysteresisKeepsAPlantThroughSpeedsBetweenTheThresholds) {
  // Enter at <= 0.5 m/s, leave above 0.8 m/s: 0.7 m/s keeps a planted foot planted but does not
  // plant a moving one.
  const std::vector<float> speed = {3, 3, 0.7f, 0.7f, 0.2f, 0.1f, 0.7f, 0.7f, 0.7f, 2, 3, 3};
  const FootSignals up = Foot(std::vector<float>(speed.size(), 3.0f), 0.5f);
  auto c = DetectContactsFromSignals(Foot(speed), up, kDt);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->left.intervals, (std::vector<ClipRange>{{4, 9}}));
  EXPECT_TRUE(c->right.intervals.empty());
  EXPECT_EQ(c->left.in_contact[3], 0);
  EXPECT_EQ(c->left.in_contact[8], 1);
}

TEST(Contacts, ShortContactsAreDroppedAndShortGapsFilled) {
  // A one-frame dip (0.033 s < 0.06 s) is noise; a one-frame spike inside a plant is filled.
  // The foot travels 0.1 m per frame between plants, so no gap is a pivot in place.
  const std::vector<float> speed = {3, 0.1f, 3, 3, 0.1f, 0.1f, 0.1f, 3, 0.1f, 0.1f, 0.1f, 3, 3};
  FootSignals walking = Foot(speed);
  for (size_t f = 0; f < speed.size(); ++f) walking.ground_position[f] = {0.0f, 0.1f * f};
  const FootSignals up = Foot(std::vector<float>(speed.size(), 3.0f), 0.5f);
  auto c = DetectContactsFromSignals(walking, up, kDt);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->left.intervals, (std::vector<ClipRange>{{4, 11}}));
  // Landing where it lifted (a heel lift, a pivot): the 2-frame gap at 2-3 is filled too.
  c = DetectContactsFromSignals(Foot(speed), up, kDt);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->left.intervals, (std::vector<ClipRange>{{1, 11}}));
}

TEST(Contacts, AFootHeldStillInTheAirIsNoContact) {
  const std::vector<float> still(20, 0.0f);
  FootSignals planted = Foot(still);
  FootSignals raised = Foot(still, 0.3f);  // 30 cm up, motionless (a held kick)
  auto c = DetectContactsFromSignals(raised, planted, kDt);
  ASSERT_TRUE(c.ok());
  EXPECT_TRUE(c->left.intervals.empty());
  EXPECT_EQ(c->right.intervals, (std::vector<ClipRange>{{0, 20}}));
  ASSERT_EQ(c->ground.size(), 20u);
  EXPECT_FLOAT_EQ(c->ground[10], 0.0f);
}

TEST(Contacts, InconsistentOptionsAreRejected) {
  const FootSignals s = Foot({0, 0, 0});
  ContactOptions bad;
  bad.exit_speed = 0.1f;  // below enter_speed
  auto c = DetectContactsFromSignals(s, s, kDt, bad);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(c.error().message.find("enter_speed"), std::string::npos);
  EXPECT_FALSE(DetectContactsFromSignals(s, Foot({0, 0}), kDt).ok());  // lengths differ
}

struct Strike {
  uint32_t frame;
  char foot;  // 'L' or 'R'
};

// Contact onsets after frame 0 (a contact under way at frame 0 is no step inside the take).
std::vector<Strike> StrikesIn(const Contacts& c, uint32_t first, uint32_t end) {
  std::vector<Strike> strikes;
  for (const auto& [foot, intervals] :
       {std::pair{'L', &c.left.intervals}, std::pair{'R', &c.right.intervals}}) {
    for (const ClipRange& r : *intervals) {
      if (r.first > 0 && r.first >= first && r.first < end) strikes.push_back({r.first, foot});
    }
  }
  std::sort(strikes.begin(), strikes.end(), [](auto a, auto b) { return a.frame < b.frame; });
  return strikes;
}

Result<Contacts> ContactsOf(const std::string& relative) {
  auto take = test::LoadTake(test::SamplePath(relative));
  if (!take.ok()) return take.error();
  auto feet = FindFootJoints(take->skeleton);
  if (!feet.ok()) return feet.error();
  return DetectContacts(*take, *feet);
}

bool HaveSamples() {
  return !test::SampleBvhFiles().empty();
}

// Counted by hand from the per-frame height and speed of each foot's lowest point (printed
// during development; the signal is very clean). The take is a loop of 6.5 s at 30 fps that
// starts with the right foot planted and the left one swinging. A planted foot moves below
// 0.05 m/s, a swinging one reaches 4 m/s, and the switch takes 2-3 frames. Left heel strikes
// (speed falls below 0.4 m/s at floor height) happen at frames 10, 44, 77, 109, 141 and 173;
// right ones at 27, 61, 93, 124, 157 and 189. That is 12 steps, 6 per foot, strictly
// alternating, about 16 frames (0.53 s) apart. The right foot's plant at frame 0 began before
// the take and is not counted.
TEST(Contacts, BandaiNormalWalkHasTwelveSteps) {
  if (!HaveSamples()) GTEST_SKIP() << "no sample corpus at " << test::SamplesDir();
  auto c = ContactsOf("bandai1/dataset-1_walk_normal_001.bvh");
  ASSERT_TRUE(c.ok()) << c.error().message;
  const std::vector<Strike> strikes = StrikesIn(*c, 0, 195);
  const std::vector<uint32_t> left = {10, 44, 77, 109, 141, 173},
                              right = {27, 61, 93, 124, 157, 189};
  ASSERT_EQ(strikes.size(), 12u);
  size_t l = 0, r = 0;
  for (size_t i = 0; i < strikes.size(); ++i) {
    EXPECT_EQ(strikes[i].foot, i % 2 == 0 ? 'L' : 'R') << "steps alternate, left first";
    const uint32_t expected = strikes[i].foot == 'L' ? left[l++] : right[r++];
    EXPECT_NEAR(static_cast<int>(strikes[i].frame), static_cast<int>(expected), 2) << i;
  }
}

// CMU 131_01 (120 fps) is a "Michael Jackson styled" start-walk-stop: a choreographed kick,
// a lunge and slides in place, then a walk, then a stance. Steps in the dance part are a matter
// of opinion, so the count is made on the walk, frames 505-800, where the pelvis travels 2.2 m
// along +Z. By hand (foot positions, heights and speeds every 8 frames): the left foot leaves
// at ~505 and lands 1 m ahead at ~567, the right lands at ~640, the left at ~709 and the right,
// after a high swing, at ~790; meanwhile the left foot slides 0.27 m sideways to close the
// stance, landing at ~788. That is 4 walking steps (L R L R) plus the closing slide: 5 contact
// onsets. The left foot's heel lift at 742-759, landing in place, is no step.
TEST(Contacts, Cmu131WalkHasFourStepsAndAClosingSlide) {
  if (!HaveSamples()) GTEST_SKIP() << "no sample corpus at " << test::SamplesDir();
  auto c = ContactsOf("cmu-3dsmax/131_01.bvh");
  ASSERT_TRUE(c.ok()) << c.error().message;
  const std::vector<Strike> strikes = StrikesIn(*c, 505, 800);
  const std::vector<Strike> expected = {{567, 'L'}, {640, 'R'}, {709, 'L'}, {788, 'L'}, {790, 'R'}};
  ASSERT_EQ(strikes.size(), expected.size());
  for (const Strike& e : expected) {
    const bool found = std::any_of(strikes.begin(), strikes.end(), [&](const Strike& s) {
      return s.foot == e.foot &&
             std::abs(static_cast<int>(s.frame) - static_cast<int>(e.frame)) <= 6;
    });
    EXPECT_TRUE(found) << e.foot << " near frame " << e.frame;
  }
}

}  // namespace
}  // namespace mogra
