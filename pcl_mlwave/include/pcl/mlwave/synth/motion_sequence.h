#pragma once

#include <pcl/mlwave/synth/expression_recipes.h>
#include <pcl/mlwave/synth/seeded_random.h>

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The time course of one BU-4DFE-style sequence: neutral, onset, apex, offset, neutral.
  *
  * BU-4DFE sequences are about 100 frames at 25 fps, starting and ending near neutral. Each phase boundary
  * is jittered per sequence; the ramps are smoothstep curves so the expression has no velocity jumps.
  */
class ExpressionTimeline
{
public:
  /** \brief Draws the phase boundaries for \a frames frames. */
  ExpressionTimeline (int frames, SeededRandom& random);

  /** \brief The fraction of the apex (0..1) at \a frame. */
  double intensity (int frame) const;

  int numFrames () const { return frames_; }
  int onsetStart () const { return onset_start_; }
  int apexStart () const { return apex_start_; }
  int offsetStart () const { return offset_start_; }
  int offsetEnd () const { return offset_end_; }

private:
  int frames_;
  int onset_start_, apex_start_, offset_start_, offset_end_;
};

/** \brief Smooth rigid head motion: a few degrees of yaw, pitch and roll and a few mm of drift, each a sum of
  * two slow sinusoids with random phases (frequencies below 1 Hz at 25 fps). */
class HeadMotion
{
public:
  struct Amplitudes
  {
    double yaw_deg = 6.0;
    double pitch_deg = 4.0;
    double roll_deg = 2.0;
    double translation = 5.0;  ///< mm
  };

  HeadMotion (const Amplitudes& amplitudes, SeededRandom& random, double fps = 25.0);
  HeadMotion (SeededRandom& random) : HeadMotion (Amplitudes (), random) {}

  /** \brief The head pose at \a frame, a rigid motion about \a centre. */
  Eigen::Affine3d pose (int frame, const Eigen::Vector3d& centre) const;

private:
  struct Wave
  {
    double amplitude, frequency, phase;
  };
  double value (const Wave (&waves)[2], double t) const;

  double fps_;
  Wave angles_[3][2];
  Wave shifts_[3][2];
};

/** \brief Fast facial motion on top of a sequence's expression: blinks and speech-like mouth motion.
  *
  * Blinks: a Poisson process of \a blinks_per_minute, the first one within the first mean interval (so that a short
  * sequence holds one); each is a Gaussian pulse of both eyeBlink shapes, 0.25 s wide or two frame intervals when the
  * sequence is sampled coarser. Speech: syllables at 3.5 to 4.5 per second, each a sin^2 pulse of jawOpen (0.1..0.4)
  * and one viseme (funnel, pucker, press, stretch, roll, shrug) at 0.3..0.8.
  */
class FacialActivity
{
public:
  /** \brief Draws the blink times and syllables of \a frames frames at \a fps. */
  FacialActivity (int frames, double fps, double blinks_per_minute, bool speech, SeededRandom& random);

  /** \brief The shape weights at \a frame (empty when neither is on). */
  BlendWeights weights (int frame) const;

  /** \brief \a base with \a extra added, each weight clamped to [0, 1]. */
  static BlendWeights combine (BlendWeights base, const BlendWeights& extra);

  const std::vector<double>& blinkTimes () const { return blink_times_; }

private:
  struct Syllable
  {
    double start, duration, jaw, strength;
    std::vector<std::string> shapes;
  };
  double fps_;
  double blink_sigma_ = 0.0;
  std::vector<double> blink_times_;
  std::vector<Syllable> syllables_;
};

} // namespace mlwave
} // namespace pcl
