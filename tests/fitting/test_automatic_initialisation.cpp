// The automatic initialisation (fitting without landmarks) on the shipped sample scan of the default model: the pose
// found without landmarks agrees with the landmarks' pose, in a turned frame and in cm too, and scans that hold no
// face are refused with NoFaceError.
#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/common/launch_config.h>
#include <pcl/mlwave/fitting/fitting_options.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/fitting/scan_fit.h>
#include <pcl/mlwave/fitting/similarity_estimation.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <functional>
#include <random>
#include <utility>
#include <vector>

namespace {

using namespace pcl::mlwave;

const std::string kSample = MLW_SOURCE_DIR "/data/sample/bs000_E_HAPPY_0";

const MultilinearWaveletModel&
defaultModel ()
{
  static const MultilinearWaveletModel model = loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz");
  return model;
}

const Mesh&
sampleScan ()
{
  static const Mesh scan = loadMesh (kSample + ".bnt.gz");
  return scan;
}

/** The pose that the sample's own (noisy) landmarks give: mean-face landmarks onto them. */
SimilarityTransform
landmarkPose ()
{
  const LandmarkMapping mapping = loadLandmarkMapping (MLW_SOURCE_DIR "/launch_configs/landmarks/bosphorus.yaml");
  const LandmarkSet data = mapping.apply (loadLandmarks (kSample + ".lm3"), UnmappedLandmarks::Skip);
  const MultilinearWaveletModel& model = defaultModel ();
  return SimilarityEstimation::estimate (model.getFaceTemplate ().landmarkPositions (model.meanShape ()), data).transform;
}

Eigen::Matrix3Xd
posedPoints (const Eigen::Matrix3Xd& points, const Eigen::Matrix3d& rotation, double scale)
{
  return scale * (rotation * points);
}

TEST (AutomaticInitialisation, FindsTheLandmarkPoseOfTheSampleScanWithoutLandmarks)
{
  const FittingTarget target = FittingTarget::fromMesh (sampleScan ());
  const AutomaticInitialisation found = initialisePoseAutomatically (defaultModel (), target);
  const SimilarityTransform truth = landmarkPose ();
  // The landmarks are noisy and the mean face is not this identity: a few degrees and percent apart at most.
  EXPECT_LT (rotationAngleDeg (found.similarity.rotation, truth.rotation), 6.0) << found.method;
  EXPECT_NEAR (found.similarity.scale / truth.scale, 1.0, 0.05);
  // The face's centre lands where the landmark pose puts it (translations alone depend on the model origin).
  const Eigen::Vector3d centre = defaultModel ().meanShape ().rowwise ().mean ();
  EXPECT_LT ((found.similarity.apply (centre) - truth.apply (centre)).norm (), 5.0);
  EXPECT_GT (found.coverage, 0.4);
  EXPECT_GT (found.scan_coverage, 0.4);
  EXPECT_EQ (found.landmarks.size (), defaultModel ().getFaceTemplate ().landmarks ().size ());
  // The placed nose tip lies on the scan near the annotated one.
  const LandmarkMapping mapping = loadLandmarkMapping (MLW_SOURCE_DIR "/launch_configs/landmarks/bosphorus.yaml");
  const LandmarkSet annotated = mapping.apply (loadLandmarks (kSample + ".lm3"), UnmappedLandmarks::Skip);
  EXPECT_LT ((found.landmarks.find ("nose_tip")->position - annotated.find ("nose_tip")->position).norm (), 6.0);
}

TEST (AutomaticInitialisation, FindsThePoseOfATurnedCentimetreScan)
{
  // Yaw 45 degrees and pitch -30 degrees of the whole scan frame, coordinates in cm: the unit is recognised, and
  // after converting, the pose found is the turned one of the upright scan.
  const FittingTarget upright = FittingTarget::fromMesh (sampleScan ());
  const AutomaticInitialisation reference = initialisePoseAutomatically (defaultModel (), upright);
  for (const auto& [yaw, pitch] : {std::pair {45.0, -30.0}, std::pair {-45.0, 30.0}}) {
    const Eigen::Matrix3d turn = (Eigen::AngleAxisd (yaw * M_PI / 180.0, Eigen::Vector3d::UnitY ()) *
                                  Eigen::AngleAxisd (pitch * M_PI / 180.0, Eigen::Vector3d::UnitX ()))
                                   .toRotationMatrix ();
    Mesh turned = sampleScan ();
    turned.vertices = posedPoints (sampleScan ().vertices, turn, 0.1);
    turned.normals.resize (3, 0);
    ASSERT_EQ (estimateScanUnit (defaultModel (), turned.vertices), LengthUnit::Centimetre);
    turned.vertices *= 10.0;
    const AutomaticInitialisation found = initialisePoseAutomatically (defaultModel (), FittingTarget::fromMesh (turned));
    EXPECT_LT (rotationAngleDeg (found.similarity.rotation, turn * reference.similarity.rotation), 3.0)
      << "yaw " << yaw << ", pitch " << pitch << ": " << found.method;
    EXPECT_NEAR (found.similarity.scale / reference.similarity.scale, 1.0, 0.02);
  }
  EXPECT_EQ (estimateScanUnit (defaultModel (), sampleScan ().vertices), LengthUnit::Millimetre);
  EXPECT_EQ (estimateScanUnit (defaultModel (), sampleScan ().vertices * 1e-3), LengthUnit::Metre);
  EXPECT_FALSE (estimateScanUnit (defaultModel (), sampleScan ().vertices * 30.0).has_value ());
}

/** Rotation (degrees) of the rigid motion laying \a placed's upper-face landmarks (brows, eye corners, nose) onto
  * \a truth's: how far a fitted face is turned by anatomy (the measure of mlw_eval init). */
double
upperFaceTurnDeg (const LandmarkSet& placed, const LandmarkSet& truth)
{
  LandmarkSet used;
  for (const auto& [left, right] : upperFaceLandmarkPairs ())
    for (const std::string& name : {left, right})
      if (placed.contains (name) && truth.contains (name))
        used.add (*placed.find (name));
  for (const std::string& name : upperFaceMidlineLandmarks ())
    if (placed.contains (name) && truth.contains (name))
      used.add (*placed.find (name));
  return rotationAngleDeg (SimilarityEstimation::estimateRigid (used, truth).transform.rotation, Eigen::Matrix3d::Identity ());
}

TEST (AutomaticInitialisation, TheSymmetryStageTurnsASlidFitBackByAnatomy)
{
  // A fit without landmarks from a pose 12 degrees off in yaw about the face's vertical axis (through the nose tip)
  // and 6 in roll: the surface stage turns most of it back, but the face stays turned along the scan by 1.6 degrees
  // (the unseen sets' identities by up to 7). The symmetry stage measures the scan's mirror plane and redoes the fit
  // from landmarks symmetric about it: 0.4 degrees from the annotation (itself noisy, 1-2 mm per landmark).
  const auto model = std::make_shared<const MultilinearWaveletModel> (loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz"));
  MultilinearWaveletFitter fitter (model);
  FittingOptions options = recommendedFittingOptions ();
  options.threads = 2;
  fitter.setOptions (options);
  const FittingTarget target = FittingTarget::fromMesh (sampleScan ());
  const LandmarkMapping mapping = loadLandmarkMapping (MLW_SOURCE_DIR "/launch_configs/landmarks/bosphorus.yaml");
  const LandmarkSet annotated = mapping.apply (loadLandmarks (kSample + ".lm3"), UnmappedLandmarks::Skip);
  const SimilarityTransform truth = landmarkPose ();
  const Eigen::Vector3d pivot = annotated.find ("nose_tip")->position;
  const Eigen::Matrix3d turn = (Eigen::AngleAxisd (12.0 * M_PI / 180.0, Eigen::Vector3d::UnitY ()) *
                                Eigen::AngleAxisd (6.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ ()))
                                 .toRotationMatrix ();
  FittingStart start;
  start.similarity = truth;
  start.similarity->rotation = turn * truth.rotation;
  start.similarity->translation = turn * (truth.translation - pivot) + pivot;
  start.run_initialisation = false;
  FitResult fit = fitter.fit (target, LandmarkSet (), start);
  const double before = upperFaceTurnDeg (fitter.modelLandmarks (fit.fitted_vertices, annotated), annotated);
  const SymmetryStage stage = refitBySymmetry (fitter, target, fit, AutomaticInitialisationOptions ());
  ASSERT_TRUE (stage.refit) << stage.outcome;
  EXPECT_TRUE (stage.plane.trusted);
  EXPECT_EQ (stage.landmarks.size (), 15u);
  EXPECT_EQ (fit.report.landmarks_used, 15);
  const double after = upperFaceTurnDeg (fitter.modelLandmarks (fit.fitted_vertices, annotated), annotated);
  EXPECT_GT (before, 1.0);
  EXPECT_LT (after, 0.5 * before);
  // The redone fit still fits: its median vertex within 1 mm of the scan.
  std::vector<double> distances;
  for (Eigen::Index v = 0; v < fit.vertex_distances.size (); ++v)
    if (fit.vertex_has_correspondence[static_cast<std::size_t> (v)])
      distances.push_back (fit.vertex_distances[v]);
  std::nth_element (distances.begin (), distances.begin () + distances.size () / 2, distances.end ());
  EXPECT_LT (distances[distances.size () / 2], 1.0);
}

/** A cloud of \a n points with the spread of a face scan. */
FittingTarget
cloud (const std::function<Eigen::Vector3d (std::mt19937&)>& draw, int n)
{
  std::mt19937 rng (7);
  Mesh mesh;
  mesh.vertices.resize (3, n);
  for (int i = 0; i < n; ++i)
    mesh.vertices.col (i) = draw (rng);
  return FittingTarget::fromMesh (mesh);
}

TEST (AutomaticInitialisation, RefusesScansThatHoldNoFace)
{
  std::uniform_real_distribution<double> unit (-1.0, 1.0);
  std::normal_distribution<double> normal;
  const FittingTarget plane =
    cloud ([&] (std::mt19937& rng) { return Eigen::Vector3d (90.0 * unit (rng), 110.0 * unit (rng), 0.0); }, 8000);
  const FittingTarget sphere = cloud (
    [&] (std::mt19937& rng) {
      Eigen::Vector3d d (normal (rng), normal (rng), std::abs (normal (rng)));
      return Eigen::Vector3d (95.0 * d.normalized ());
    },
    8000);
  const FittingTarget random =
    cloud ([&] (std::mt19937& rng) { return Eigen::Vector3d (80.0 * unit (rng), 100.0 * unit (rng), 50.0 * unit (rng)); }, 8000);
  for (const auto& [name, target] : {std::pair<std::string, const FittingTarget*> {"plane", &plane},
                                     {"half sphere", &sphere}, {"random points", &random}}) {
    try {
      initialisePoseAutomatically (defaultModel (), *target);
      ADD_FAILURE () << name << ": a face was found";
    }
    catch (const NoFaceError& error) {
      EXPECT_NE (std::string (error.what ()).find ("no face found"), std::string::npos) << name << ": " << error.what ();
    }
  }
  EXPECT_THROW (initialisePoseAutomatically (defaultModel (), FittingTarget (Eigen::Matrix3Xd::Random (3, 10))),
                NoFaceError);
  AutomaticInitialisationOptions bad;
  bad.min_coverage = 1.5;
  EXPECT_THROW (bad.validate (), InvalidInputError);
}

/** The sample scan with a hand-sized occluder over \a landmark: the scan points within \a radius of it across the
  * viewing direction are hidden, and a palm with a forearm to the side (a slightly curved sheet, 1.5 mm spacing)
  * stands \a distance mm in front of it, as mlw_synth's hands do (their palms' fronts: 20 to 40 mm). */
Mesh
occludedSample (const std::string& landmark, double radius, double distance = 20.0)
{
  const MultilinearWaveletModel& model = defaultModel ();
  const SimilarityTransform pose = landmarkPose ();
  const Eigen::Vector3d centre = pose.apply (model.getFaceTemplate ().landmarkPosition (landmark, model.meanShape ()));
  const Eigen::Vector3d view = pose.rotation.col (2), across = pose.rotation.col (0), up = pose.rotation.col (1);
  const Mesh& scan = sampleScan ();
  std::vector<Eigen::Vector3d> kept;
  for (Eigen::Index i = 0; i < scan.vertices.cols (); ++i) {
    const Eigen::Vector3d d = scan.vertices.col (i) - centre;
    if ((d - d.dot (view) * view).norm () > radius)
      kept.push_back (scan.vertices.col (i));
  }
  for (double u = -radius; u <= radius + 110.0; u += 1.5)
    for (double v = -radius; v <= radius; v += 1.5) {
      if (u < radius && u * u + v * v > radius * radius)
        continue;  // the palm is round, the forearm beyond it straight
      if (u >= radius && std::abs (v) > 0.7 * radius)
        continue;
      const double bulge = -0.004 * (u * u + v * v) / (1.0 + 0.004 * std::abs (u));
      kept.push_back (centre + (distance + bulge) * view + u * across + v * up);
    }
  Mesh occluded;
  occluded.vertices.resize (3, static_cast<Eigen::Index> (kept.size ()));
  for (std::size_t i = 0; i < kept.size (); ++i)
    occluded.vertices.col (static_cast<Eigen::Index> (i)) = kept[i];
  return occluded;
}

TEST (AutomaticInitialisation, AcceptsTheRightPoseUnderAHandOverTheMouth)
{
  // The hand's points cost the robust residual its truncation each (about 22 mm^2 here, over max_residual), but the
  // uncovered face fits closely: accepted by the close residual, at the pose of the unoccluded scan.
  AutomaticInitialisationOptions options;
  options.max_residual = 18.0;
  const AutomaticInitialisation reference = initialisePoseAutomatically (defaultModel (), FittingTarget::fromMesh (sampleScan ()));
  const FittingTarget target = FittingTarget::fromMesh (occludedSample ("upper_lip_outer_middle", 40.0));
  const AutomaticInitialisation found = initialisePoseAutomatically (defaultModel (), target, options);
  EXPECT_LT (rotationAngleDeg (found.similarity.rotation, reference.similarity.rotation), 3.0) << found.method;
  EXPECT_NEAR (found.similarity.scale / reference.similarity.scale, 1.0, 0.02);
  EXPECT_GT (found.robust_residual, options.max_residual);
  EXPECT_LT (found.close_residual, options.max_close_residual);
  EXPECT_FALSE (found.occlusion_aware);
}

TEST (AutomaticInitialisation, FindsTheFaceUnderAHandOverAnEyeOrTheNoseBySearchingOcclusionAware)
{
  // A hand over an eye or the nose: the plain search refuses the scan (pulled onto the hand, it fits too badly). The
  // occlusion-aware search lets the face hide behind the hand (its points there cost hidden_cost and pair with
  // nothing) and finds the unoccluded scan's pose. Measured: 1.7 and 1.2 degrees.
  const AutomaticInitialisation reference = initialisePoseAutomatically (defaultModel (), FittingTarget::fromMesh (sampleScan ()));
  AutomaticInitialisationOptions plain, retry;
  retry.occlusion_retry = true;
  struct Hand { const char* over; double radius, distance; };
  for (const Hand& hand : {Hand {"eye_left_inner_corner", 35.0, 35.0}, Hand {"nose_tip", 45.0, 25.0}}) {
    const FittingTarget target = FittingTarget::fromMesh (occludedSample (hand.over, hand.radius, hand.distance));
    EXPECT_THROW (initialisePoseAutomatically (defaultModel (), target, plain), NoFaceError) << hand.over;
    const AutomaticInitialisation found = initialisePoseAutomatically (defaultModel (), target, retry);
    EXPECT_TRUE (found.occlusion_aware) << hand.over;
    EXPECT_NE (found.method.find ("occlusion-aware"), std::string::npos) << found.method;
    EXPECT_LT (rotationAngleDeg (found.similarity.rotation, reference.similarity.rotation), 3.0) << hand.over << ": " << found.method;
    EXPECT_NEAR (found.similarity.scale / reference.similarity.scale, 1.0, 0.02) << hand.over;
  }
}

TEST (AutomaticInitialisation, RefusesAHandOverBothEyesRatherThanGuess)
{
  // A hand of 45 mm radius over both eyes and the brows leaves too little to tell the face from its upside-down twin:
  // both searches refuse it, naming both reasons. (A robust residual limit of 22 instead of 18 lets the plain search
  // accept a pose 19 degrees off here.)
  const FittingTarget target = FittingTarget::fromMesh (occludedSample ("nose_saddle_left", 45.0, 25.0));
  AutomaticInitialisationOptions retry;
  retry.occlusion_retry = true;
  try {
    const AutomaticInitialisation found = initialisePoseAutomatically (defaultModel (), target, retry);
    ADD_FAILURE () << "accepted: " << found.method;
  }
  catch (const NoFaceError& error) {
    EXPECT_NE (std::string (error.what ()).find ("; occlusion-aware: no face found"), std::string::npos) << error.what ();
  }
}

} // namespace

namespace {

TEST (AutomaticInitialisation, TheLaunchConfigsInitialisationSectionSetsTheSearchAndRejectsUnknownKeys)
{
  const LaunchConfig config = LaunchConfig::parse ("initialisation:\n  occluded: true\n  min_coverage: 0.6\n"
                                                   "  max_residual: 12.5\n  roll_steps: 8\n  occluder_gap: 7\n",
                                                   "test.yaml");
  const AutomaticInitialisationOptions options = loadAutomaticInitialisationOptions (config);
  EXPECT_TRUE (options.occlusion_retry);
  EXPECT_EQ (options.min_coverage, 0.6);
  EXPECT_EQ (options.max_residual, 12.5);
  EXPECT_EQ (options.roll_steps, 8);
  EXPECT_EQ (options.occluder_gap, 7.0);
  EXPECT_EQ (options.min_scan_coverage, AutomaticInitialisationOptions ().min_scan_coverage);  // untouched
  const AutomaticInitialisationOptions symmetry = loadAutomaticInitialisationOptions (LaunchConfig::parse (
    "initialisation:\n  symmetry_refinement: false\n  symmetry_radius: 60\n  symmetry_below_nose_tip: 5\n"
    "  symmetry_min_inlier_share: 0.9\n", "symmetry.yaml"));
  EXPECT_FALSE (symmetry.symmetry_refinement);
  EXPECT_EQ (symmetry.symmetry.radius, 60.0);
  EXPECT_EQ (symmetry.symmetry.below_nose_tip, 5.0);
  EXPECT_EQ (symmetry.symmetry.min_inlier_share, 0.9);
  const auto message = [] (const std::string& yaml) {
    try {
      loadAutomaticInitialisationOptions (LaunchConfig::parse (yaml, "bad.yaml"));
    }
    catch (const FileError& error) {
      return std::string (error.what ());
    }
    return std::string ("no error");
  };
  EXPECT_NE (message ("initialisation:\n  min_coverag: 0.6\n").find ("bad.yaml: unknown initialisation parameter 'initialisation.min_coverag'"),
             std::string::npos);
  EXPECT_NE (message ("initialisation:\n  min_coverage: 1.5\n").find ("min_coverage must be in [0, 1]"), std::string::npos);
  EXPECT_NE (message ("initialisation:\n  symmetry_min_inlier_share: 2\n").find ("min_inlier_share must be in [0, 1]"),
             std::string::npos);
  EXPECT_NE (message ("initialisation:\n  occluded: maybe\n").find ("bad.yaml"), std::string::npos);
  // A section spelt the American way, or a scalar where the section belongs, is not silently ignored.
  EXPECT_NE (message ("initialization:\n  min_coverage: 0.6\n").find ("unknown section 'initialization'"), std::string::npos);
  EXPECT_NE (message ("initialisation: true\n").find ("unknown initialisation parameter 'initialisation'"), std::string::npos);
  // A config without the section leaves every default.
  EXPECT_FALSE (loadAutomaticInitialisationOptions (LaunchConfig::parse ("fit:\n  threads: 1\n", "f.yaml")).occlusion_retry);
}

TEST (AutomaticInitialisation, TheShippedConfigsSayTheLibraryDefaults)
{
  // The section in fit_static / fit_smooth / fit_paper / track_bu4dfe documents the defaults of the search; a change to
  // either must be made in both, or a user reading the config is told a limit the search does not use. (The symmetry
  // stage's switch is the one departure: below.)
  const AutomaticInitialisationOptions defaults;
  for (const char* name : {"fit_static.yaml", "fit_smooth.yaml", "fit_paper.yaml", "track_bu4dfe.yaml"}) {
    const LaunchConfig config = LaunchConfig::load (std::string (MLW_SOURCE_DIR "/launch_configs/") + name);
    ASSERT_TRUE (config.has ("initialisation.min_coverage")) << name;
    const AutomaticInitialisationOptions shipped = loadAutomaticInitialisationOptions (config);
    // Every field the section can set.
    EXPECT_EQ (shipped.occlusion_retry, defaults.occlusion_retry) << name;
    EXPECT_EQ (shipped.occlusion_aware, defaults.occlusion_aware) << name;
    EXPECT_EQ (shipped.rank_by_close_residual, defaults.rank_by_close_residual) << name;
    const std::vector<std::pair<double, double>> numbers = {
      {shipped.core_radius, defaults.core_radius}, {shipped.centre_shift, defaults.centre_shift},
      {shipped.trim_min_fraction, defaults.trim_min_fraction}, {shipped.residual_truncation, defaults.residual_truncation},
      {shipped.close_truncation, defaults.close_truncation}, {shipped.tilt_deg, defaults.tilt_deg},
      {shipped.distinct_rotation_deg, defaults.distinct_rotation_deg}, {shipped.occluder_gap, defaults.occluder_gap},
      {shipped.hidden_cost, defaults.hidden_cost}, {shipped.scale_prior_sigma, defaults.scale_prior_sigma},
      {shipped.inlier_distance, defaults.inlier_distance}, {shipped.min_coverage, defaults.min_coverage},
      {shipped.min_scan_coverage, defaults.min_scan_coverage}, {shipped.max_residual, defaults.max_residual},
      {shipped.max_close_residual, defaults.max_close_residual}, {shipped.min_scale, defaults.min_scale},
      {shipped.max_scale, defaults.max_scale}, {shipped.ambiguity_ratio, defaults.ambiguity_ratio},
      {shipped.ambiguity_rotation_deg, defaults.ambiguity_rotation_deg},
      {double (shipped.roll_steps), double (defaults.roll_steps)},
      {double (shipped.refined_hypotheses), double (defaults.refined_hypotheses)},
      {double (shipped.coarse_points), double (defaults.coarse_points)},
      {double (shipped.fine_points), double (defaults.fine_points)},
      {double (shipped.coarse_rounds), double (defaults.coarse_rounds)},
      {double (shipped.fine_rounds), double (defaults.fine_rounds)}};
    for (std::size_t i = 0; i < numbers.size (); ++i)
      EXPECT_EQ (numbers[i].first, numbers[i].second) << name << ", field " << i;
  }
  // The symmetry stage runs after fitScan's landmark-free fit; the static configs list its settings. A sequence's
  // first frame runs it on request, and track_bu4dfe.yaml turns it off (it cost 0.6 points on the validation
  // sequences, docs/fitting/automatic_initialisation.md).
  EXPECT_TRUE (defaults.symmetry_refinement);
  EXPECT_FALSE (loadAutomaticInitialisationOptions (LaunchConfig::load (MLW_SOURCE_DIR "/launch_configs/track_bu4dfe.yaml"))
                  .symmetry_refinement);
  for (const char* name : {"fit_static.yaml", "fit_smooth.yaml", "fit_paper.yaml"}) {
    const LaunchConfig config = LaunchConfig::load (std::string (MLW_SOURCE_DIR "/launch_configs/") + name);
    ASSERT_TRUE (config.has ("initialisation.symmetry_min_inlier_share")) << name;
    const AutomaticInitialisationOptions shipped = loadAutomaticInitialisationOptions (config);
    EXPECT_EQ (shipped.symmetry_refinement, defaults.symmetry_refinement) << name;
    EXPECT_EQ (shipped.symmetry.radius, defaults.symmetry.radius) << name;
    EXPECT_EQ (shipped.symmetry.below_nose_tip, defaults.symmetry.below_nose_tip) << name;
    EXPECT_EQ (shipped.symmetry.min_inlier_share, defaults.symmetry.min_inlier_share) << name;
  }
}

} // namespace
