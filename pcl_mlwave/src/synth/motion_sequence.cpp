#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/motion_sequence.h>

#include <algorithm>
#include <cmath>

namespace pcl {
namespace mlwave {

namespace {
constexpr double kPi = 3.14159265358979323846;

double
smoothstep (double x)
{
  x = std::clamp (x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
} // namespace

ExpressionTimeline::ExpressionTimeline (int frames, SeededRandom& random) : frames_ (frames)
{
  if (frames < 8)
    throw InvalidInputError ("an expression sequence needs at least 8 frames, got " + std::to_string (frames));
  const auto at = [frames] (double fraction) { return static_cast<int> (std::lround (fraction * (frames - 1))); };
  onset_start_ = at (random.uniform (0.05, 0.15));
  apex_start_ = std::max (onset_start_ + 1, at (random.uniform (0.30, 0.40)));
  offset_start_ = std::max (apex_start_ + 1, at (random.uniform (0.55, 0.65)));
  offset_end_ = std::max (offset_start_ + 1, at (random.uniform (0.80, 0.90)));
}

double
ExpressionTimeline::intensity (int frame) const
{
  if (frame <= onset_start_ || frame >= offset_end_)
    return 0.0;
  if (frame < apex_start_)
    return smoothstep (static_cast<double> (frame - onset_start_) / (apex_start_ - onset_start_));
  if (frame <= offset_start_)
    return 1.0;
  return 1.0 - smoothstep (static_cast<double> (frame - offset_start_) / (offset_end_ - offset_start_));
}

HeadMotion::HeadMotion (const Amplitudes& amplitudes, SeededRandom& random, double fps) : fps_ (fps)
{
  const double angle_amplitudes[3] = {amplitudes.yaw_deg, amplitudes.pitch_deg, amplitudes.roll_deg};
  for (int axis = 0; axis < 3; ++axis)
    for (int k = 0; k < 2; ++k) {
      angles_[axis][k] = {angle_amplitudes[axis] * kPi / 180.0 * (k == 0 ? 0.7 : 0.3), random.uniform (0.1, 0.6) * (k + 1),
                          random.uniform (0.0, 2.0 * kPi)};
      shifts_[axis][k] = {amplitudes.translation * (k == 0 ? 0.7 : 0.3), random.uniform (0.05, 0.4) * (k + 1),
                          random.uniform (0.0, 2.0 * kPi)};
    }
}

double
HeadMotion::value (const Wave (&waves)[2], double t) const
{
  double sum = 0.0;
  for (const Wave& wave : waves)
    sum += wave.amplitude * (std::sin (2.0 * kPi * wave.frequency * t + wave.phase) - std::sin (wave.phase));
  return sum;  // zero at t = 0: the sequence starts from the given pose
}

FacialActivity::FacialActivity (int frames, double fps, double blinks_per_minute, bool speech, SeededRandom& random)
: fps_ (fps)
{
  if (!(fps > 0.0) || !(blinks_per_minute >= 0.0))
    throw InvalidInputError ("facial activity: fps must be positive and the blink rate >= 0");
  const double duration = frames / fps;
  if (blinks_per_minute > 0.0) {
    const double interval = 60.0 / blinks_per_minute;
    blink_sigma_ = std::max (0.25, 2.0 / fps) / 2.355;  // the pulse's full width at half maximum
    for (double t = random.uniform (0.0, std::min (interval, duration)); t < duration;
         t += -std::log (std::max (1e-12, random.uniform ())) * interval)
      blink_times_.push_back (t);
  }
  if (speech) {
    static const std::vector<std::vector<std::string>> visemes = {
      {"mouthFunnel"}, {"mouthPucker"}, {"mouthPress_L", "mouthPress_R"}, {"mouthStretch_L", "mouthStretch_R"},
      {"mouthRollLower", "mouthRollUpper"}, {"mouthShrugUpper"}};
    for (double t = 0.0; t < duration;) {
      Syllable syllable;
      syllable.start = t;
      syllable.duration = 1.0 / random.uniform (3.5, 4.5);
      syllable.jaw = random.uniform (0.1, 0.4);
      syllable.strength = random.uniform (0.3, 0.8);
      syllable.shapes = visemes[std::min (visemes.size () - 1, static_cast<std::size_t> (random.uniform () * visemes.size ()))];
      t += syllable.duration;
      syllables_.push_back (std::move (syllable));
    }
  }
}

BlendWeights
FacialActivity::weights (int frame) const
{
  const double t = frame / fps_;
  BlendWeights weights;
  double blink = 0.0;
  for (double centre : blink_times_)
    blink = std::max (blink, std::exp (-0.5 * (t - centre) * (t - centre) / (blink_sigma_ * blink_sigma_)));
  if (blink > 1e-3) {
    weights["eyeBlink_L"] = blink;
    weights["eyeBlink_R"] = blink;
  }
  for (const Syllable& syllable : syllables_)
    if (t >= syllable.start && t < syllable.start + syllable.duration) {
      const double phase = std::sin (kPi * (t - syllable.start) / syllable.duration);
      weights["jawOpen"] = syllable.jaw * phase * phase;
      for (const std::string& shape : syllable.shapes)
        weights[shape] = syllable.strength * phase * phase;
    }
  return weights;
}

BlendWeights
FacialActivity::combine (BlendWeights base, const BlendWeights& extra)
{
  for (const auto& [shape, weight] : extra)
    base[shape] = std::clamp (base[shape] + weight, 0.0, 1.0);
  return base;
}

Eigen::Affine3d
HeadMotion::pose (int frame, const Eigen::Vector3d& centre) const
{
  const double t = frame / fps_;
  Eigen::Affine3d pose = Eigen::Affine3d::Identity ();
  pose.translate (centre + Eigen::Vector3d (value (shifts_[0], t), value (shifts_[1], t), value (shifts_[2], t)));
  pose.rotate (Eigen::AngleAxisd (value (angles_[0], t), Eigen::Vector3d::UnitY ()) *
               Eigen::AngleAxisd (value (angles_[1], t), Eigen::Vector3d::UnitX ()) *
               Eigen::AngleAxisd (value (angles_[2], t), Eigen::Vector3d::UnitZ ()));
  pose.translate (-centre);
  return pose;
}

} // namespace mlwave
} // namespace pcl
