#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/similarity_estimation.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <random>

using namespace pcl::mlwave;

namespace {
SimilarityTransform
knownSimilarity ()
{
  SimilarityTransform t;
  t.scale = 1.7;
  t.rotation = Eigen::AngleAxisd (0.9, Eigen::Vector3d (0.3, -1.0, 0.4).normalized ()).toRotationMatrix ();
  t.translation = Eigen::Vector3d (12.0, -30.0, 7.5);
  return t;
}

/** A face-like set of Bosphorus landmarks (mm, +x = subject's left), asymmetric enough to be realistic. */
LandmarkSet
bosphorusFace ()
{
  LandmarkSet set;
  set.add ("Outer left eyebrow", {48, 42, 8});
  set.add ("Inner left eyebrow", {14, 44, 14});
  set.add ("Inner right eyebrow", {-15, 43, 14});
  set.add ("Outer right eyebrow", {-47, 41, 7});
  set.add ("Outer left eye corner", {45, 30, 2});
  set.add ("Inner left eye corner", {16, 29, 8});
  set.add ("Inner right eye corner", {-17, 30, 8});
  set.add ("Outer right eye corner", {-44, 31, 1});
  set.add ("Nose tip", {0, 0, 40});
  set.add ("Left nose peak", {16, -5, 20});
  set.add ("Right nose peak", {-15, -6, 21});
  set.add ("Left mouth corner", {26, -32, 12});
  set.add ("Right mouth corner", {-25, -31, 12});
  set.add ("Chin middle", {1, -62, 18});
  return set;
}

LandmarkSet
transformed (const LandmarkSet& set, const SimilarityTransform& t, double noise, unsigned seed)
{
  std::mt19937 rng (seed);
  std::normal_distribution<double> normal (0.0, noise);
  LandmarkSet result;
  for (const Landmark& l : set)
    result.add (l.name, t.apply (l.position) + Eigen::Vector3d (normal (rng), normal (rng), normal (rng)));
  return result;
}

/** \a count points uniformly in a 100 mm cube about the origin. */
Eigen::Matrix3Xd
randomPoints (Eigen::Index count, unsigned seed)
{
  std::mt19937 rng (seed);
  std::uniform_real_distribution<double> uniform (-50.0, 50.0);
  Eigen::Matrix3Xd points (3, count);
  for (Eigen::Index i = 0; i < points.size (); ++i)
    points.data ()[i] = uniform (rng);
  return points;
}
} // namespace

TEST (SimilarityEstimation, RecoversAKnownSimilarityExactlyFromNoiseFreePoints)
{
  const Eigen::Matrix3Xd source = randomPoints (10, 7);
  const SimilarityTransform truth = knownSimilarity ();
  const SimilarityFit fit = SimilarityEstimation::estimate (source, truth.apply (source));
  EXPECT_NEAR (fit.transform.scale, truth.scale, 1e-9);
  EXPECT_LT ((fit.transform.rotation - truth.rotation).cwiseAbs ().maxCoeff (), 1e-9);
  EXPECT_LT ((fit.transform.translation - truth.translation).cwiseAbs ().maxCoeff (), 1e-9);
  EXPECT_LT (fit.rms_error, 1e-9);
  EXPECT_EQ (fit.num_pairs, 10u);
}

TEST (SimilarityEstimation, TheRigidEstimateKeepsScaleOneAndFindsTheRotationOfAScaledCopy)
{
  const Eigen::Matrix3Xd source = randomPoints (12, 8);
  SimilarityTransform truth = knownSimilarity ();
  truth.scale = 1.0;
  const SimilarityFit rigid = SimilarityEstimation::estimateRigid (source, truth.apply (source));
  EXPECT_EQ (rigid.transform.scale, 1.0);
  EXPECT_LT ((rigid.transform.rotation - truth.rotation).cwiseAbs ().maxCoeff (), 1e-9);
  EXPECT_LT ((rigid.transform.translation - truth.translation).cwiseAbs ().maxCoeff (), 1e-9);
  EXPECT_LT (rigid.rms_error, 1e-9);
  // A copy 20 % larger: the rotation is still found, the size difference stays in the error.
  truth.scale = 1.2;
  const Eigen::Matrix3Xd target = truth.apply (source);
  const SimilarityFit scaled = SimilarityEstimation::estimateRigid (source, target);
  EXPECT_EQ (scaled.transform.scale, 1.0);
  EXPECT_LT ((scaled.transform.rotation - truth.rotation).cwiseAbs ().maxCoeff (), 1e-9);
  // The centroids meet, and what is left is the 20 % of the source's spread that a rigid motion cannot take.
  const Eigen::Vector3d source_centroid = source.rowwise ().mean (), target_centroid = target.rowwise ().mean ();
  EXPECT_LT ((scaled.transform.apply (source_centroid) - target_centroid).norm (), 1e-9);
  const double spread = std::sqrt ((source.colwise () - source_centroid).colwise ().squaredNorm ().mean ());
  EXPECT_NEAR (scaled.rms_error, 0.2 * spread, 1e-9);
}

TEST (SimilarityEstimation, ThreeNonCollinearPairsAreEnough)
{
  Eigen::Matrix3Xd source (3, 3);
  source << 0, 10, 0, 0, 0, 20, 5, 5, 5;
  const SimilarityTransform truth = knownSimilarity ();
  const SimilarityFit fit = SimilarityEstimation::estimate (source, truth.apply (source));
  EXPECT_NEAR (fit.transform.scale, truth.scale, 1e-9);
  EXPECT_LT ((fit.transform.rotation - truth.rotation).cwiseAbs ().maxCoeff (), 1e-9);
  EXPECT_NEAR (fit.transform.rotation.determinant (), 1.0, 1e-12);
}

TEST (SimilarityEstimation, ZeroWeightsRemovePairsAndWeightsPullTheFit)
{
  Eigen::Matrix3Xd source (3, 5);
  source << 0, 10, 0, 3, 7, 0, 0, 20, 4, -9, 5, 5, 5, 11, -2;
  const SimilarityTransform truth = knownSimilarity ();
  Eigen::Matrix3Xd target = truth.apply (source);
  target.col (4) += Eigen::Vector3d (100, -50, 30);  // an outlier, weighted out
  Eigen::VectorXd weights (5);
  weights << 1, 2, 0.5, 3, 0;
  const SimilarityFit fit = SimilarityEstimation::estimate (source, target, weights);
  EXPECT_EQ (fit.num_pairs, 4u);
  EXPECT_NEAR (fit.transform.scale, truth.scale, 1e-9);
  EXPECT_LT (fit.rms_error, 1e-9);
  EXPECT_GT (SimilarityEstimation::estimate (source, target).rms_error, 10.0);
}

TEST (SimilarityEstimation, NoiseGivesASmallError)
{
  const LandmarkSet model = bosphorusFace ();
  const SimilarityTransform truth = knownSimilarity ();
  const LandmarkSet data = transformed (model, truth, 0.5, 3);  // 0.5 mm noise on ~100 mm faces
  const SimilarityFit fit = SimilarityEstimation::estimate (model, data);
  EXPECT_NEAR (fit.transform.scale, truth.scale, 0.02);
  EXPECT_LT ((fit.transform.rotation - truth.rotation).norm (), 0.02);
  EXPECT_LT ((fit.transform.translation - truth.translation).norm (), 1.5);
  EXPECT_GT (fit.rms_error, 0.2);  // the noise is seen ...
  EXPECT_LT (fit.rms_error, 1.0);  // ... and nothing more
}

TEST (SimilarityEstimation, NeverReturnsAReflection)
{
  Eigen::Matrix3Xd source (3, 5);
  source << 0, 10, 0, 0, 4, 0, 0, 10, 0, 3, 0, 0, 0, 10, 6;
  Eigen::Matrix3Xd mirrored = source;
  mirrored.row (0) *= -1.0;
  const SimilarityFit fit = SimilarityEstimation::estimate (source, mirrored);
  EXPECT_NEAR (fit.transform.rotation.determinant (), 1.0, 1e-12);
  EXPECT_LT ((fit.transform.rotation * fit.transform.rotation.transpose () - Eigen::Matrix3d::Identity ()).norm (), 1e-12);
  EXPECT_GT (fit.rms_error, 1.0);
}

TEST (SimilarityEstimation, RejectsTooFewCollinearAndMismatchedInput)
{
  Eigen::Matrix3Xd two (3, 2);
  two << 0, 1, 0, 1, 0, 1;
  EXPECT_THROW (SimilarityEstimation::estimate (two, two), InvalidInputError);
  Eigen::Matrix3Xd line (3, 4);
  line << 0, 1, 2, 3, 0, 2, 4, 6, 0, -1, -2, -3;
  EXPECT_THROW (SimilarityEstimation::estimate (line, line), InvalidInputError);
  Eigen::Matrix3Xd three (3, 3);
  three << 0, 10, 0, 0, 0, 20, 5, 5, 5;
  EXPECT_THROW (SimilarityEstimation::estimate (three, line), InvalidInputError);
  EXPECT_THROW (SimilarityEstimation::estimate (three, three, Eigen::Vector3d (1, -1, 1)), InvalidInputError);
  EXPECT_THROW (SimilarityEstimation::estimate (three, three, Eigen::Vector3d (1, 0, 1)), InvalidInputError);
  Eigen::Matrix3Xd nan = three;
  nan (1, 1) = std::nan ("");
  EXPECT_THROW (SimilarityEstimation::estimate (three, nan), InvalidInputError);
}

TEST (SimilarityTransform, InverseUndoesTheTransform)
{
  const SimilarityTransform t = knownSimilarity ();
  const Eigen::Vector3d p (3, -4, 5);
  EXPECT_LT ((t.inverse ().apply (t.apply (p)) - p).norm (), 1e-12);
  EXPECT_LT ((t.matrix () * p.homogeneous ()).head<3> ().isApprox (t.apply (p)) ? 0.0 : 1.0, 0.5);
}

TEST (SimilarityTransform, CompositionAppliesTheRightOperandFirst)
{
  const SimilarityTransform a = knownSimilarity ();
  SimilarityTransform b;
  b.scale = 0.9;
  b.rotation = Eigen::AngleAxisd (0.4, Eigen::Vector3d (1, 2, -1).normalized ()).toRotationMatrix ();
  b.translation = Eigen::Vector3d (-2, 7, 1);
  const Eigen::Vector3d p (3, -4, 5);
  EXPECT_LT (((a * b).apply (p) - a.apply (b.apply (p))).norm (), 1e-12);
  EXPECT_GT (((b * a).apply (p) - a.apply (b.apply (p))).norm (), 1.0);  // not commutative
  EXPECT_LT (((a * a.inverse ()).apply (p) - p).norm (), 1e-12);
}

TEST (DetectMirroredLabelling, SwappedLeftRightLabelsAreDetected)
{
  const LandmarkSet model = bosphorusFace ();
  const LandmarkSet data = swapLabels (transformed (model, knownSimilarity (), 0.5, 4), bosphorusLeftRightSwaps ());
  const MirroredLabellingResult result = detectMirroredLabelling (model, data, bosphorusLeftRightSwaps ());
  EXPECT_TRUE (result.determined);
  EXPECT_TRUE (result.mirrored);
  EXPECT_GT (result.as_given.rms_error, 10.0 * result.swapped.rms_error);
  EXPECT_NEAR (result.swapped.transform.scale, 1.7, 0.02);
}

TEST (DetectMirroredLabelling, CorrectLabelsAreNotReportedMirrored)
{
  const LandmarkSet model = bosphorusFace ();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const LandmarkSet data = transformed (model, knownSimilarity (), 1.5, seed);  // heavy noise
    const MirroredLabellingResult result = detectMirroredLabelling (model, data, bosphorusLeftRightSwaps ());
    EXPECT_TRUE (result.determined);
    EXPECT_FALSE (result.mirrored) << "seed " << seed;
    EXPECT_LT (result.as_given.rms_error, result.swapped.rms_error);
  }
}

TEST (DetectMirroredLabelling, UndeterminedWithoutSwapPairsOrEnoughLandmarks)
{
  const LandmarkSet model = bosphorusFace ();
  const LandmarkSet data = transformed (model, knownSimilarity (), 0.0, 1);
  EXPECT_FALSE (detectMirroredLabelling (model, data, templateLeftRightSwaps ()).determined);  // other naming
  LandmarkSet few;
  for (const char* name : {"Outer left eye corner", "Outer right eye corner", "Nose tip"})
    few.add (name, data.find (name)->position);
  EXPECT_FALSE (detectMirroredLabelling (model, few, bosphorusLeftRightSwaps ()).determined);
  EXPECT_THROW (detectMirroredLabelling (model, data, {{"Nose tip", "Nose tip"}}), InvalidInputError);
}

TEST (SwapLabels, SwapsPairsBothWaysAndKeepsTheRest)
{
  LandmarkSet set;
  set.add ("Left mouth corner", {1, 0, 0});
  set.add ("Nose tip", {0, 0, 1});
  set.add ("Right mouth corner", {-1, 0, 0});
  const LandmarkSet swapped = swapLabels (set, bosphorusLeftRightSwaps ());
  ASSERT_EQ (swapped.size (), 3u);
  EXPECT_EQ (swapped[0].name, "Right mouth corner");
  EXPECT_EQ (swapped[1].name, "Nose tip");
  EXPECT_EQ (swapped[2].name, "Left mouth corner");
  EXPECT_EQ (swapped[0].position, Eigen::Vector3d (1, 0, 0));
  EXPECT_EQ (swapLabels (swapped, bosphorusLeftRightSwaps ()), set);
}
