#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/motion_sequence.h>

#include <gtest/gtest.h>

using namespace pcl::mlwave;

TEST (ExpressionTimeline, RisesToApexAndFallsBackToNeutralWithoutJumps)
{
  SeededRandom random (1);
  const ExpressionTimeline timeline (100, random);
  EXPECT_EQ (timeline.intensity (0), 0.0);
  EXPECT_EQ (timeline.intensity (99), 0.0);
  EXPECT_EQ (timeline.intensity ((timeline.apexStart () + timeline.offsetStart ()) / 2), 1.0);
  double largest_step = 0.0;
  for (int f = 1; f < 100; ++f)
    largest_step = std::max (largest_step, std::abs (timeline.intensity (f) - timeline.intensity (f - 1)));
  // A smoothstep over >= 15 frames changes by at most 1.5 / 15 per frame.
  EXPECT_LT (largest_step, 0.11);
  EXPECT_LT (timeline.onsetStart (), timeline.apexStart ());
  EXPECT_LT (timeline.offsetStart (), timeline.offsetEnd ());
  EXPECT_THROW (ExpressionTimeline (3, random), InvalidInputError);
}

TEST (HeadMotion, StartsAtIdentityAndMovesSmoothlyWithinItsAmplitudes)
{
  SeededRandom random (2);
  const HeadMotion motion (random);
  const Eigen::Vector3d centre (0, 0, 100);
  EXPECT_TRUE (motion.pose (0, centre).matrix ().isIdentity (1e-12));
  double largest_angle = 0.0, largest_step = 0.0;
  for (int f = 1; f < 100; ++f) {
    const Eigen::AngleAxisd angle (motion.pose (f, centre).rotation ());
    largest_angle = std::max (largest_angle, angle.angle ());
    const Eigen::Vector3d moved = motion.pose (f, centre) * centre, before = motion.pose (f - 1, centre) * centre;
    largest_step = std::max (largest_step, (moved - before).norm ());
  }
  EXPECT_LT (largest_angle, 0.25);  // below about 14 degrees (6 + 4 + 2, twice the wave amplitude)
  EXPECT_GT (largest_angle, 0.005);
  EXPECT_LT (largest_step, 1.5);    // mm per frame at 25 fps
}

TEST (FacialActivity, BlinksCloseBothEyesAndSpeechOpensTheJawPerSyllable)
{
  // 2 s at 6 fps: the first blink falls within the sequence, and is at least two frame intervals wide.
  SeededRandom random (3);
  const FacialActivity activity (12, 6.0, 15.0, true, random);
  ASSERT_FALSE (activity.blinkTimes ().empty ());
  EXPECT_LT (activity.blinkTimes ().front (), 2.0);
  double blink = 0.0, jaw = 0.0, jaw_min = 1.0;
  int speaking = 0;
  for (int f = 0; f < 12; ++f) {
    BlendWeights weights = activity.weights (f);
    blink = std::max (blink, weights["eyeBlink_L"]);
    EXPECT_EQ (weights["eyeBlink_L"], weights["eyeBlink_R"]);
    jaw = std::max (jaw, weights["jawOpen"]);
    jaw_min = std::min (jaw_min, weights["jawOpen"]);
    speaking += weights["jawOpen"] > 0.02 ? 1 : 0;
  }
  EXPECT_GT (blink, 0.8);  // the frame nearest the blink shows the eyes almost shut
  EXPECT_GT (jaw, 0.05);
  EXPECT_LE (jaw, 0.4);
  EXPECT_GE (jaw_min, 0.0);
  EXPECT_GE (speaking, 4) << "syllables at about 4 per second open the jaw on most frames";

  SeededRandom other (3);
  EXPECT_TRUE (FacialActivity (12, 6.0, 0.0, false, other).weights (5).empty ());
  const BlendWeights combined = FacialActivity::combine ({{"jawOpen", 0.9}, {"browDown_L", 0.5}}, {{"jawOpen", 0.3}});
  EXPECT_EQ (combined.at ("jawOpen"), 1.0);  // clamped
  EXPECT_EQ (combined.at ("browDown_L"), 0.5);
  SeededRandom third (3);
  EXPECT_THROW (FacialActivity (12, 0.0, 10.0, false, third), InvalidInputError);
}
