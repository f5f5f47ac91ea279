#include "fitting/small_model.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/fitting/similarity_estimation.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/common/launch_config.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <thread>

#include <cmath>

namespace {

using namespace pcl::mlwave;
using fitting_test::cleanScan;
using fitting_test::knownSimilarity;
using fitting_test::landmarkedModel;
using fitting_test::landmarksOn;
using fitting_test::randomWeights;
using fitting_test::smallTemplate;

FittingOptions
smallModelOptions (FittingSolver solver = FittingSolver::LevelProblem)
{
  FittingOptions options;
  options.solver = solver;
  options.vertex_sampling_levels = -1;
  options.max_correspondence_distance = 15.0;
  options.landmark_smoothing_weight = 0.0;
  options.threads = 2;
  return options;
}

struct Truth
{
  Eigen::MatrixXd identity, expression;
  Eigen::Matrix3Xd shape;
};

Truth
truthOf (const MultilinearWaveletModel& model, double spread, unsigned seed)
{
  Truth truth;
  randomWeights (model, spread, seed, truth.identity, truth.expression);
  truth.shape = model.synthesise (truth.identity, truth.expression);
  return truth;
}

/** A random face of the small model (\a spread training standard deviations, \a seed) scanned clean under
  * knownSimilarity (), with its exact landmarks: what most fitter tests start from. */
struct CleanCase
{
  MultilinearWaveletModel::ConstPtr model;
  Truth truth;
  SimilarityTransform similarity;
  FittingTarget target;
  LandmarkSet landmarks;
};

CleanCase
cleanCase (double spread, unsigned seed)
{
  auto model = landmarkedModel ();
  Truth truth = truthOf (*model, spread, seed);
  const SimilarityTransform similarity = knownSimilarity ();
  FittingTarget target = cleanScan (model->getFaceTemplate (), truth.shape, similarity);
  LandmarkSet landmarks = landmarksOn (model->getFaceTemplate (), truth.shape, similarity);
  return {std::move (model), std::move (truth), similarity, std::move (target), std::move (landmarks)};
}

double
maxVertexError (const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b)
{
  return (a - b).colwise ().norm ().maxCoeff ();
}

double
rmsVertexError (const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b)
{
  return std::sqrt ((a - b).colwise ().squaredNorm ().mean ());
}

/** The largest |w - mean| / stddev over a fit's identity and expression weights, skipping the components the
  * training never moved (rounding-level spreads): at most lambda where the box held. */
double
largestBoxDistance (const FitResult& fit, const MultilinearWaveletModel::Coefficients& k)
{
  double largest = 0.0;
  const auto scan = [&] (const Eigen::MatrixXd& w, const Eigen::MatrixXd& mean, const Eigen::MatrixXd& stddev) {
    for (Eigen::Index i = 0; i < w.size (); ++i)
      if (stddev.data ()[i] >= 1e-9)
        largest = std::max (largest, std::abs (w.data ()[i] - mean.data ()[i]) / stddev.data ()[i]);
  };
  scan (fit.identity_weights, k.identity_mean, k.identity_stddev);
  scan (fit.expression_weights, k.expression_mean, k.expression_stddev);
  return largest;
}

TEST (MultilinearWaveletFitter, RecoversAKnownSimilarityAndShapeFromACleanScan)
{
  const CleanCase scan = cleanCase (0.3, 11);
  const auto& [model, truth, similarity, target, landmarks] = scan;
  MultilinearWaveletFitter fitter (model);
  fitter.setOptions (smallModelOptions ());
  const FitResult fit = fitter.fit (target, landmarks);

  // The mean face lies several mm from the truth; the fit must close that to well under a millimetre.
  const Eigen::Matrix3Xd expected = similarity.apply (truth.shape);
  const double start_rms = rmsVertexError (similarity.apply (model->meanShape ()), expected);
  EXPECT_GT (start_rms, 0.5);
  EXPECT_LT (rmsVertexError (fit.fitted_vertices, expected), std::min (0.15, 0.25 * start_rms)) << "start " << start_rms << " mm";
  EXPECT_LT (maxVertexError (fit.fitted_vertices, expected), 0.8);
  // The similarity is recovered (weights are not: w2 -> a w2, w3 -> w3 / a is the same face).
  EXPECT_NEAR (fit.similarity.scale, similarity.scale, 0.01);
  EXPECT_LT (Eigen::AngleAxisd (fit.similarity.rotation.transpose () * similarity.rotation).angle (), 0.01);
  EXPECT_LT ((fit.similarity.translation - similarity.translation).norm (), 0.6);
  EXPECT_LT (fit.report.similarity_landmark_rms, 1.0);
  // Every unmasked vertex found its surface, and the distances are those of the final fit.
  for (std::size_t g = 0; g < fit.vertex_has_correspondence.size (); ++g)
    EXPECT_EQ (fit.vertex_has_correspondence[g], 1);
  EXPECT_LT (fit.vertex_distances.maxCoeff (), 6.0);
  EXPECT_EQ (fit.report.landmarks_used, 8);
}

TEST (MultilinearWaveletFitter, EachLevelTakesItsVertexTermsAtItsOwnSampling)
{
  const CleanCase scan = cleanCase (0.3, 19);
  const auto& [model, truth, similarity, target, landmarks] = scan;
  const auto fitWith = [&] (std::vector<int> per_level) {
    FittingOptions options = smallModelOptions ();
    options.vertex_sampling_levels_per_level = std::move (per_level);
    MultilinearWaveletFitter fitter (model);
    fitter.setOptions (options);
    return fitter.fit (target, landmarks);
  };
  const FitResult everywhere = fitWith ({});
  // A list that repeats the scalar (-1: every vertex) is the same fit, bit for bit.
  EXPECT_EQ (fitWith ({-1, -1, -1}).fitted_vertices, everywhere.fitted_vertices);
  // Level 0 sampled at its own vertices only, the other levels as before: a different fit.
  const FitResult level0_own = fitWith ({0});
  EXPECT_GT (maxVertexError (level0_own.fitted_vertices, everywhere.fitted_vertices), 1e-6);

  // A start's list (a tracked frame's) overrides the options' for its levels, as the options' own list would.
  MultilinearWaveletFitter fitter (model);
  fitter.setOptions (smallModelOptions ());
  FittingStart start;
  start.vertex_sampling_levels_per_level = {0};
  EXPECT_EQ (fitter.fit (target, landmarks, start).fitted_vertices, level0_own.fitted_vertices);
  start.vertex_sampling_levels_per_level = {-1, -1};
  EXPECT_EQ (fitter.fit (target, landmarks, start).fitted_vertices, everywhere.fitted_vertices);
}

/** A clean scan of \a truth whose grid rows 3-6, columns 7-11 are hidden by a plate 4 mm in front of the face, tilted
  * 70 degrees (its points' normals), as a hand's fingers rest on a cheek; \a region gets the hidden grid vertices. */
FittingTarget
scanBehindATiltedPlate (const FaceTemplate& face, const Eigen::Matrix3Xd& truth, const SimilarityTransform& similarity,
                        std::vector<Eigen::Index>& region)
{
  const GridSize grid = face.grid ();
  const auto hidden = [] (double x, double y) { return x >= 65.0 && x <= 115.0 && -y >= 25.0 && -y <= 65.0; };
  const FittingTarget clean = cleanScan (face, truth, similarity);
  const SimilarityTransform back = similarity.inverse ();
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < clean.size (); ++i) {
    const Eigen::Vector3d p = back.apply (Eigen::Vector3d (clean.points ().col (i)));
    if (!hidden (p.x (), p.y ()))
      kept.push_back (i);
  }
  std::vector<Eigen::Vector3d> plate;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      const Eigen::Index g = grid.index (r, c);
      if (hidden (face.neutral () (0, g), face.neutral () (1, g)))
        region.push_back (g);
    }
  for (double x = 65.0; x <= 115.0; x += 2.5)
    for (double y = 25.0; y <= 65.0; y += 2.5)
      plate.push_back (similarity.apply (Eigen::Vector3d (x, -y, 4.0 + 5.0 * std::sin (3 * x / 120.0))));
  Eigen::Matrix3Xd points (3, static_cast<Eigen::Index> (kept.size () + plate.size ()));
  Eigen::Matrix3Xd normals (3, points.cols ());
  const Eigen::Vector3d tilted =
    similarity.rotation * Eigen::Vector3d (std::sin (70.0 * M_PI / 180.0), 0.0, std::cos (70.0 * M_PI / 180.0));
  for (std::size_t k = 0; k < kept.size (); ++k) {
    points.col (static_cast<Eigen::Index> (k)) = clean.points ().col (kept[k]);
    normals.col (static_cast<Eigen::Index> (k)) = clean.normals ().col (kept[k]);
  }
  for (std::size_t k = 0; k < plate.size (); ++k) {
    points.col (static_cast<Eigen::Index> (kept.size () + k)) = plate[k];
    normals.col (static_cast<Eigen::Index> (kept.size () + k)) = tilted;
  }
  return FittingTarget (std::move (points), std::move (normals));
}

TEST (MultilinearWaveletFitter, TheNormalTestKeepsTheFaceOffAnOccluderRestingOnIt)
{
  const auto model = landmarkedModel ();
  const Truth truth = truthOf (*model, 0.3, 29);
  const SimilarityTransform similarity = knownSimilarity ();
  const FaceTemplate& face = model->getFaceTemplate ();
  std::vector<Eigen::Index> region;
  const FittingTarget target = scanBehindATiltedPlate (face, truth.shape, similarity, region);
  ASSERT_GE (region.size (), 15u);
  const LandmarkSet landmarks = landmarksOn (face, truth.shape, similarity);
  const Eigen::Matrix3Xd expected = similarity.apply (truth.shape);
  const auto fitWith = [&] (double angle, std::vector<double> per_level) {
    FittingOptions options = smallModelOptions ();
    options.max_normal_angle_deg = angle;
    options.max_normal_angle_deg_per_level = std::move (per_level);
    MultilinearWaveletFitter fitter (model);
    fitter.setOptions (options);
    return fitter.fit (target, landmarks);
  };
  const auto regionRms = [&] (const FitResult& fit) {
    return rmsVertexError (fit.fitted_vertices (Eigen::all, region), expected (Eigen::all, region));
  };
  const auto pairedInRegion = [&] (const FitResult& fit) {
    int paired = 0;
    for (Eigen::Index g : region)
      paired += fit.vertex_has_correspondence[static_cast<std::size_t> (g)];
    return paired;
  };
  const FitResult untested = fitWith (180.0, {});
  const FitResult tested = fitWith (50.0, {});
  // Without the test the hidden part is pulled towards the plate in front of it (as far as the small model bends:
  // 0.48 mm rms); with it the plate's points (70 degrees off) pair with nothing, and the model fills the part from
  // the rest of the face (0.13 mm).
  EXPECT_GT (regionRms (untested), 0.3);
  EXPECT_LT (regionRms (tested), 0.5 * regionRms (untested)) << regionRms (tested) << " against " << regionRms (untested);
  EXPECT_GT (pairedInRegion (untested), static_cast<int> (region.size ()) / 2);
  EXPECT_EQ (pairedInRegion (tested), 0);

  // The per-level angles act on the passes' searches only; the final search, which gives the result's pairs, takes
  // max_normal_angle_deg. No test on any level's passes: the untested fit, with the tested fit's final pairs.
  const FitResult passes_untested = fitWith (50.0, {180.0, 180.0, 180.0});
  EXPECT_EQ (passes_untested.fitted_vertices, untested.fitted_vertices);
  EXPECT_EQ (pairedInRegion (passes_untested), 0);
}

TEST (MultilinearWaveletFitter, ThePaperSchemeReachesTheSameFace)
{
  const CleanCase scan = cleanCase (0.3, 12);
  const auto& [model, truth, similarity, target, landmarks] = scan;
  MultilinearWaveletFitter fitter (model);
  fitter.setOptions (smallModelOptions (FittingSolver::PerCoefficient));
  const FitResult paper = fitter.fit (target, landmarks);
  EXPECT_LT (rmsVertexError (paper.fitted_vertices, similarity.apply (truth.shape)), 0.3);
  fitter.setOptions (smallModelOptions (FittingSolver::LevelProblem));
  const FitResult level = fitter.fit (target, landmarks);
  EXPECT_LT (rmsVertexError (paper.fitted_vertices, level.fitted_vertices), 0.3);
}

TEST (MultilinearWaveletFitter, WeightsStayInsideTheBoxWhenTheScanLiesOutsideIt)
{
  const auto model = landmarkedModel ();
  const Truth truth = truthOf (*model, 4.0, 13);  // far outside +/- 1 standard deviation
  const SimilarityTransform similarity = knownSimilarity ();
  MultilinearWaveletFitter fitter (model);
  FittingOptions options = smallModelOptions ();
  options.smoothing_weight = 10.0;
  fitter.setOptions (options);
  const FitResult fit = fitter.fit (cleanScan (model->getFaceTemplate (), truth.shape, similarity),
                                    landmarksOn (model->getFaceTemplate (), truth.shape, similarity));
  const MultilinearWaveletModel::Coefficients& k = model->getCoefficients ();
  // Initialisation allows lambda = 1, surface fitting 0.5 widened to what initialisation reached: never
  // beyond one standard deviation, and the box is active somewhere.
  const double largest = largestBoxDistance (fit, k);
  EXPECT_LE (largest, 1.0 + 1e-9);
  EXPECT_GT (largest, 0.99);
}

TEST (MultilinearWaveletFitter, ActiveSetRoundsKeepTheBoxAndFitCloserWhereItBinds)
{
  // A face of one standard deviation, beyond the surface stage's box (0.5, widened to what initialisation
  // reached), under smoothing: many weights end on a bound, where Ceres' projected steps lose most of their
  // predicted decrease. Rounds that hold those weights keep every weight in the box and, in the same iteration
  // budget, lay the face closer to the truth.
  const auto model = landmarkedModel ();
  const Truth truth = truthOf (*model, 1.0, 13);
  const SimilarityTransform similarity = knownSimilarity ();
  const FittingTarget target = cleanScan (model->getFaceTemplate (), truth.shape, similarity);
  const LandmarkSet landmarks = landmarksOn (model->getFaceTemplate (), truth.shape, similarity);
  FittingOptions options = smallModelOptions ();
  options.smoothing_weight = 10.0;
  MultilinearWaveletFitter fitter (model);
  fitter.setOptions (options);
  const FitResult projected = fitter.fit (target, landmarks);
  options.active_set_iterations = 2;
  fitter.setOptions (options);
  const FitResult rounds = fitter.fit (target, landmarks);
  EXPECT_LE (largestBoxDistance (rounds, model->getCoefficients ()), 1.0 + 1e-9);
  EXPECT_LT (rmsVertexError (rounds.model_shape, truth.shape), 0.95 * rmsVertexError (projected.model_shape, truth.shape));
  EXPECT_LT (rounds.report.passes.back ().final_cost, projected.report.passes.back ().final_cost);
}

TEST (MultilinearWaveletFitter, SmoothingStencilsComputedOnFirstUseGiveTheFitsOfAFreshFitter)
{
  // The fitter computes the smoothing stencils of a level's vertices when a problem first needs them: a fit that
  // smooths only while initialising (coarse vertices) leaves the fine ones for a later smoothed fit. That later
  // fit, level solver or paper solver, must equal the same fit on a fresh fitter bit for bit.
  const CleanCase scan = cleanCase (0.5, 21);
  const auto& [model, truth, similarity, target, landmarks] = scan;
  FittingOptions coarse = smallModelOptions ();
  coarse.landmark_smoothing_weight = 100.0;
  coarse.landmark_last_level = 0;
  coarse.vertex_sampling_levels = 0;  // the initialisation smooths at the base vertices only
  FittingOptions smoothed = smallModelOptions ();
  smoothed.smoothing_weight = 10.0;
  for (const FittingSolver solver : {FittingSolver::LevelProblem, FittingSolver::PerCoefficient}) {
    smoothed.solver = solver;
    MultilinearWaveletFitter reused (model);
    reused.setOptions (coarse);
    const FitResult first = reused.fit (target, landmarks);
    reused.setOptions (smoothed);
    const FitResult later = reused.fit (target, landmarks);
    MultilinearWaveletFitter fresh (model);
    fresh.setOptions (smoothed);
    const FitResult alone = fresh.fit (target, landmarks);
    EXPECT_EQ (later.fitted_vertices, alone.fitted_vertices) << toString (solver);
    EXPECT_EQ (later.identity_weights, alone.identity_weights) << toString (solver);
    // The fitter gathers its shape per vertex: bit for bit the model's synthesis of the fitted weights (a resumed
    // track rebuilds its state by the latter).
    EXPECT_EQ (alone.model_shape, model->synthesise (alone.identity_weights, alone.expression_weights)) << toString (solver);
    // Two fits at once on a fresh fitter fill the stencils once between them and give the sequential fit.
    MultilinearWaveletFitter shared (model);
    shared.setOptions (smoothed);
    FitResult concurrent[2];
    std::thread other ([&] { concurrent[1] = shared.fit (target, landmarks); });
    concurrent[0] = shared.fit (target, landmarks);
    other.join ();
    EXPECT_EQ (concurrent[0].fitted_vertices, alone.fitted_vertices) << toString (solver);
    EXPECT_EQ (concurrent[1].fitted_vertices, alone.fitted_vertices) << toString (solver);
    // The smoothing acts: the smoothed fit is not the unsmoothed one.
    FittingOptions plain = smoothed;
    plain.smoothing_weight = 0.0;
    fresh.setOptions (plain);
    EXPECT_GT (maxVertexError (fresh.fit (target, landmarks).fitted_vertices, alone.fitted_vertices), 1e-6) << toString (solver);
    EXPECT_GT (maxVertexError (first.fitted_vertices, alone.fitted_vertices), 1e-6);
  }
}

TEST (MultilinearWaveletFitter, CorrectsAMirroredLabellingWithAWarning)
{
  const CleanCase scan = cleanCase (0.3, 14);
  const auto& [model, truth, similarity, target, landmarks] = scan;
  MultilinearWaveletFitter fitter (model);
  fitter.setOptions (smallModelOptions ());
  const FitResult fit = fitter.fit (target, swapLabels (landmarks, templateLeftRightSwaps ()));
  EXPECT_TRUE (fit.report.mirrored_landmarks_corrected);
  ASSERT_EQ (fit.report.warnings.size (), 1u);
  EXPECT_NE (fit.report.warnings[0].find ("mirrored"), std::string::npos);
  EXPECT_LT (rmsVertexError (fit.fitted_vertices, similarity.apply (truth.shape)), 0.15);

  const FitResult plain = fitter.fit (target, landmarks);
  EXPECT_FALSE (plain.report.mirrored_landmarks_corrected);
  EXPECT_TRUE (plain.report.warnings.empty ());
}

TEST (MultilinearWaveletFitter, TrackingStartHoldsTheIdentityAndUsesThePreviousFrame)
{
  const CleanCase scan = cleanCase (0.3, 15);
  const auto& [model, truth, similarity, target, landmarks] = scan;
  MultilinearWaveletFitter fitter (model);
  FittingOptions options = smallModelOptions ();
  options.temporal_weight = 1.0;
  fitter.setOptions (options);
  FittingStart start;
  start.identity_weights = model->getCoefficients ().identity_mean;
  start.similarity = similarity;
  start.run_initialisation = false;
  start.fit_identity = false;
  start.previous_shape = model->meanShape ();
  const FitResult fit = fitter.fit (target, LandmarkSet (), start);
  EXPECT_EQ (fit.identity_weights, start.identity_weights);
  EXPECT_EQ (fit.similarity.matrix (), similarity.matrix ());
  EXPECT_NE (fit.expression_weights, model->getCoefficients ().expression_mean);
}

/** A tracked frame whose temporal weight dwarfs the surface term: the fit must land on the previous shape, which
  * the coefficient form reaches only if the wavelet analysis gives the previous shape's own coefficients. */
Eigen::Matrix3Xd
fitUnderHeavyTemporalTerm (TemporalTerm form, const MultilinearWaveletModel::ConstPtr& model, const Truth& previous,
                           const FittingTarget& target, const SimilarityTransform& similarity)
{
  MultilinearWaveletFitter fitter (model);
  FittingOptions options = smallModelOptions ();
  options.temporal_weight = 1e4;
  options.temporal_term = form;
  options.solver_function_tolerance = 1e-12;
  options.max_solver_iterations = 30;
  fitter.setOptions (options);
  FittingStart start;
  start.identity_weights = previous.identity;  // held: the expression alone is linear, the solves exact
  start.similarity = similarity;
  start.run_initialisation = false;
  start.fit_identity = false;
  start.previous_shape = previous.shape;
  return fitter.fit (target, LandmarkSet (), start).model_shape;
}

TEST (MultilinearWaveletFitter, TemporalTermInEitherFormHoldsThePreviousShape)
{
  const auto model = landmarkedModel ();
  const Truth previous = truthOf (*model, 0.3, 21);
  Truth moved = previous;
  Truth other = truthOf (*model, 0.3, 22);
  moved.expression = other.expression;
  moved.shape = model->synthesise (moved.identity, moved.expression);
  const SimilarityTransform similarity = knownSimilarity ();
  const FittingTarget target = cleanScan (model->getFaceTemplate (), moved.shape, similarity);
  const double apart = rmsVertexError (previous.shape, moved.shape);
  ASSERT_GT (apart, 0.1);
  for (TemporalTerm form : {TemporalTerm::Vertices, TemporalTerm::Coefficients}) {
    const Eigen::Matrix3Xd fitted = fitUnderHeavyTemporalTerm (form, model, previous, target, similarity);
    EXPECT_LT (rmsVertexError (fitted, previous.shape), 0.02 * apart) << toString (form);
  }
  EXPECT_EQ (parseTemporalTerm ("coefficients"), TemporalTerm::Coefficients);
  EXPECT_THROW (parseTemporalTerm ("frames"), InvalidInputError);
}

TEST (MultilinearWaveletFitter, TemporalTermInCoefficientsIsAsLightAsTheVertexFormAtTheSameWeight)
{
  const auto model = landmarkedModel ();
  const Truth previous = truthOf (*model, 0.3, 23);
  Truth moved = previous;
  moved.expression = truthOf (*model, 0.3, 24).expression;
  moved.shape = model->synthesise (moved.identity, moved.expression);
  const SimilarityTransform similarity = knownSimilarity ();
  const FittingTarget target = cleanScan (model->getFaceTemplate (), moved.shape, similarity);
  const auto fitWith = [&] (double weight, TemporalTerm form) {
    MultilinearWaveletFitter fitter (model);
    FittingOptions options = smallModelOptions ();
    options.temporal_weight = weight;
    options.temporal_term = form;
    fitter.setOptions (options);
    FittingStart start;
    start.identity_weights = previous.identity;
    start.expression_weights = previous.expression;
    start.similarity = similarity;
    start.run_initialisation = false;
    start.fit_identity = false;
    start.previous_shape = previous.shape;
    return rmsVertexError (fitter.fit (target, LandmarkSet (), start).model_shape, moved.shape);
  };
  const double free = fitWith (0.0, TemporalTerm::Vertices);
  const double vertices = fitWith (0.2, TemporalTerm::Vertices);
  const double coefficients = fitWith (0.2, TemporalTerm::Coefficients);
  // Measured: no temporal term 0.254, vertices 0.1549, coefficients 0.1553 mm RMS (the previous shape: 0.188). The
  // coefficient form is the diagonal of the vertex form's Gram: the same pull, to within a few per cent.
  EXPECT_NEAR (coefficients, vertices, 0.05 * vertices) << "no temporal term: " << free;
  EXPECT_GT (std::abs (free - vertices), 0.2 * vertices) << "the term must matter at this weight";
}

TEST (MultilinearWaveletFitter, RejectsTooFewLandmarksNamingTheCounts)
{
  const auto model = landmarkedModel ();
  const Truth truth = truthOf (*model, 0.3, 16);
  const FittingTarget target = cleanScan (model->getFaceTemplate (), truth.shape, SimilarityTransform ());
  LandmarkSet few;
  few.add ("nose_tip", model->getFaceTemplate ().landmarkPosition ("nose_tip", truth.shape));
  few.add ("chin_middle", model->getFaceTemplate ().landmarkPosition ("chin_middle", truth.shape));
  few.add ("unknown_point", Eigen::Vector3d::Zero ());
  MultilinearWaveletFitter fitter (model);
  fitter.setOptions (smallModelOptions ());
  try {
    fitter.fit (target, few);
    FAIL () << "too few landmarks accepted";
  }
  catch (const InvalidInputError& error) {
    EXPECT_NE (std::string (error.what ()).find ("at least 4 landmarks"), std::string::npos) << error.what ();
    EXPECT_NE (std::string (error.what ()).find ("2 of the 3"), std::string::npos) << error.what ();
  }
}

TEST (MultilinearWaveletFitter, RejectsLandmarksFarFromTheScanNamingThem)
{
  const auto model = landmarkedModel ();
  const Truth truth = truthOf (*model, 0.3, 17);
  const FittingTarget target = cleanScan (model->getFaceTemplate (), truth.shape, SimilarityTransform ());
  LandmarkSet landmarks = landmarksOn (model->getFaceTemplate (), truth.shape, SimilarityTransform ());
  LandmarkSet moved;
  for (const Landmark& landmark : landmarks)
    moved.add (landmark.name, landmark.position + (landmark.name == "nose_tip" ? Eigen::Vector3d (0, 0, 60) : Eigen::Vector3d::Zero ()));
  MultilinearWaveletFitter fitter (model);
  fitter.setOptions (smallModelOptions ());
  try {
    fitter.fit (target, moved);
    FAIL () << "a landmark 60 mm off the scan was accepted";
  }
  catch (const InvalidInputError& error) {
    EXPECT_NE (std::string (error.what ()).find ("nose_tip"), std::string::npos) << error.what ();
    EXPECT_EQ (std::string (error.what ()).find ("chin_middle"), std::string::npos) << error.what ();
  }
}

TEST (MultilinearWaveletFitter, RejectsBadStartsOptionsAndTargets)
{
  const auto model = landmarkedModel ();
  MultilinearWaveletFitter fitter (model);
  FittingOptions options;
  options.max_correspondence_distance = -1.0;
  EXPECT_THROW (fitter.setOptions (options), InvalidInputError);
  options = FittingOptions ();
  options.min_landmarks = 2;
  EXPECT_THROW (fitter.setOptions (options), InvalidInputError);
  EXPECT_THROW (MultilinearWaveletFitter (nullptr), InvalidInputError);
  EXPECT_THROW (FittingTarget (Eigen::Matrix3Xd ()), InvalidInputError);
  EXPECT_THROW (FittingTarget::fromMesh (Mesh ()), InvalidInputError);

  const Truth truth = truthOf (*model, 0.3, 18);
  const FittingTarget target = cleanScan (model->getFaceTemplate (), truth.shape, SimilarityTransform ());
  FittingStart start;
  start.identity_weights = Eigen::MatrixXd::Zero (2, 5);
  fitter.setOptions (smallModelOptions ());
  const LandmarkSet landmarks = landmarksOn (model->getFaceTemplate (), truth.shape, SimilarityTransform ());
  EXPECT_THROW (fitter.fit (target, landmarks, start), InvalidInputError);
  FittingStart sampled;
  sampled.vertex_sampling_levels_per_level = {2, -2};
  EXPECT_THROW (fitter.fit (target, landmarks, sampled), InvalidInputError);
}

/** Landmarks that a wrong similarity would give: \a truth scaled by 1.1 and turned by 5 degrees about their centroid. */
LandmarkSet
landmarksOfAWrongPose (const FaceTemplate& face, const Eigen::Matrix3Xd& shape, const SimilarityTransform& truth)
{
  const LandmarkSet exact = landmarksOn (face, shape, truth);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  for (const Landmark& landmark : exact)
    centroid += landmark.position / static_cast<double> (exact.size ());
  const Eigen::Matrix3d turn = Eigen::AngleAxisd (5.0 * M_PI / 180.0, Eigen::Vector3d (0.2, 1.0, 0.3).normalized ()).toRotationMatrix ();
  LandmarkSet wrong;
  for (const Landmark& landmark : exact)
    wrong.add (landmark.name, centroid + 1.1 * (turn * (landmark.position - centroid)));
  return wrong;
}

TEST (MultilinearWaveletFitter, ThePoseFromTheSurfaceCorrectsLandmarksWithATenPercentScaleAndFiveDegreeError)
{
  // The shipped model's mean face (the small test model is nearly flat, which leaves in-plane scale unobservable
  // by point-to-plane pairs) under a known pose, scanned as its triangulated surface; the landmarks say 10 % too
  // large and 5 degrees off. The shape is held, so what the fit must find is the pose.
  const auto model = std::make_shared<const MultilinearWaveletModel> (loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz"));
  const FaceTemplate& face = model->getFaceTemplate ();
  const Eigen::Matrix3Xd shape = model->meanShape ();
  SimilarityTransform similarity;
  similarity.rotation = Eigen::AngleAxisd (0.3, Eigen::Vector3d (0.2, 1.0, 0.1).normalized ()).toRotationMatrix ();
  similarity.translation = Eigen::Vector3d (4.0, -8.0, 650.0);
  Mesh scan = face.mesh (similarity.apply (shape));
  const FittingTarget target = FittingTarget::fromMesh (scan);
  const LandmarkSet wrong = landmarksOfAWrongPose (face, shape, similarity);
  FittingOptions options;
  options.max_landmark_surface_distance = 0.0;  // the wrong landmarks float off the scan
  options.surface_landmark_weight = 0.03;
  options.threads = 2;
  FittingStart start;
  start.fit_identity = false;
  start.fit_expression = false;
  MultilinearWaveletFitter fitter (model);

  // The paper's schedule keeps the landmarks' similarity: about 10 % too large.
  options.similarity_refinement_last_level = -1;
  fitter.setOptions (options);
  const FitResult fixed = fitter.fit (target, wrong, start);
  EXPECT_GT (std::abs (fixed.similarity.scale - 1.0), 0.08);
  EXPECT_EQ (fixed.report.similarity_refinements, 0);

  // Refined from the surface: scale within 1 %, the rotation error cut from 5 to under 1.5 degrees (the rest is the
  // wrong landmarks' pull on the in-plane rotation, which point-to-plane pairs constrain least), the face error
  // to under a third.
  options.similarity_refinement_last_level = 5;
  fitter.setOptions (options);
  const FitResult refined = fitter.fit (target, wrong, start);
  EXPECT_LT (std::abs (refined.similarity.scale - 1.0), 0.01) << refined.similarity.scale;
  EXPECT_LT (Eigen::AngleAxisd (refined.similarity.rotation.transpose () * similarity.rotation).angle () * 180.0 / M_PI, 1.5);
  EXPECT_GT (Eigen::AngleAxisd (fixed.similarity.rotation.transpose () * similarity.rotation).angle () * 180.0 / M_PI, 4.0);
  EXPECT_LT (rmsVertexError (refined.fitted_vertices, similarity.apply (shape)), 1.5);
  EXPECT_LT (rmsVertexError (refined.fitted_vertices, similarity.apply (shape)),
             rmsVertexError (fixed.fitted_vertices, similarity.apply (shape)) / 3.0);
  EXPECT_GT (refined.report.similarity_refinements, 0);
}

TEST (MultilinearWaveletFitter, AScalePriorHoldsTheScaleOfAMetricScanWhenTheShapeIsFree)
{
  const auto model = landmarkedModel ();
  const Truth truth = truthOf (*model, 0.3, 32);
  SimilarityTransform similarity = knownSimilarity ();
  similarity.scale = 1.0;  // a scan in mm of a face the model can hold
  const FittingTarget target = cleanScan (model->getFaceTemplate (), truth.shape, similarity);
  const LandmarkSet wrong = landmarksOfAWrongPose (model->getFaceTemplate (), truth.shape, similarity);
  FittingOptions options = smallModelOptions ();
  options.max_landmark_surface_distance = 0.0;
  options.surface_landmark_weight = 0.03;
  options.similarity_refinement_last_level = 2;
  MultilinearWaveletFitter fitter (model);
  fitter.setOptions (options);
  const FitResult free_scale = fitter.fit (target, wrong);
  options.scale_prior_sigma = 0.005;
  fitter.setOptions (options);
  const FitResult prior = fitter.fit (target, wrong);
  // Without the prior the shape space and the pose share the 10 % the landmarks got wrong.
  EXPECT_GT (std::abs (free_scale.similarity.scale - 1.0), 0.03) << free_scale.similarity.scale;
  EXPECT_LT (std::abs (prior.similarity.scale - 1.0), 0.01) << prior.similarity.scale;
  EXPECT_LT (rmsVertexError (prior.fitted_vertices, similarity.apply (truth.shape)),
             rmsVertexError (free_scale.fitted_vertices, similarity.apply (truth.shape)));
}

TEST (FittingOptions, LaunchConfigKeysOverrideDefaultsAndUnknownKeysAreErrors)
{
  const LaunchConfig config = LaunchConfig::parse (
    "fit:\n  solver: paper\n  smoothing_weight: 100\n  surface_passes: [3, 2, 1]\n  threads: 2\n", "fit.yaml");
  const FittingOptions options = loadFittingOptions (config);
  EXPECT_EQ (options.solver, FittingSolver::PerCoefficient);
  EXPECT_EQ (options.smoothing_weight, 100.0);
  EXPECT_EQ (options.surface_passes, (std::vector<int> {3, 2, 1}));
  EXPECT_EQ (options.threads, 2u);
  EXPECT_EQ (options.landmark_passes, 4);  // untouched default

  try {
    loadFittingOptions (LaunchConfig::parse ("fit:\n  smoothing_wieght: 100\n", "typo.yaml"));
    FAIL ();
  }
  catch (const FileError& error) {
    EXPECT_NE (std::string (error.what ()).find ("typo.yaml"), std::string::npos);
    EXPECT_NE (std::string (error.what ()).find ("fit.smoothing_wieght"), std::string::npos);
  }
  EXPECT_THROW (loadFittingOptions (LaunchConfig::parse ("fit:\n  solver: fast\n", "s.yaml")), FileError);
  EXPECT_THROW (loadFittingOptions (LaunchConfig::parse ("fit:\n  surface_passes: [1, x]\n", "p.yaml")), FileError);
  EXPECT_THROW (loadFittingOptions (LaunchConfig::parse ("fit:\n  max_correspondence_distance: 0\n", "t.yaml")), FileError);

  const FittingOptions v2 = loadFittingOptions (LaunchConfig::parse (
    "fit:\n  surface_loss: cauchy\n  surface_loss_scale: 0.5\n  surface_landmark_weight: 0.1\n"
    "  similarity_refinement_last_level: 3\n  scale_prior_sigma: 0.02\n  surface_box_half_width_per_level: [4, 3, 2]\n"
    "  surface_box_half_width: 1.5\n",
    "v2.yaml"));
  EXPECT_EQ (v2.surface_loss, SurfaceLoss::Cauchy);
  EXPECT_EQ (v2.surface_loss_scale, 0.5);
  EXPECT_EQ (v2.surface_landmark_weight, 0.1);
  EXPECT_EQ (v2.similarity_refinement_last_level, 3);
  EXPECT_EQ (v2.scale_prior_sigma, 0.02);
  EXPECT_EQ (v2.surfaceBoxHalfWidth (0), 4.0);
  EXPECT_EQ (v2.surfaceBoxHalfWidth (2), 2.0);
  EXPECT_EQ (v2.surfaceBoxHalfWidth (5), 1.5);
  EXPECT_THROW (loadFittingOptions (LaunchConfig::parse ("fit:\n  surface_loss: tukey\n", "l.yaml")), FileError);
  EXPECT_THROW (loadFittingOptions (LaunchConfig::parse ("fit:\n  surface_box_half_width_per_level: [1, -2]\n", "b.yaml")),
                FileError);
  const FittingOptions sampled = loadFittingOptions (
    LaunchConfig::parse ("fit:\n  vertex_sampling_levels: 3\n  vertex_sampling_levels_per_level: [-1, 0]\n", "v.yaml"));
  EXPECT_EQ (sampled.vertexSamplingLevels (0), -1);
  EXPECT_EQ (sampled.vertexSamplingLevels (1), 0);
  EXPECT_EQ (sampled.vertexSamplingLevels (2), 3);
  EXPECT_THROW (loadFittingOptions (LaunchConfig::parse ("fit:\n  vertex_sampling_levels_per_level: [2, -2]\n", "n.yaml")),
                FileError);
  const FittingOptions angled = loadFittingOptions (
    LaunchConfig::parse ("fit:\n  max_normal_angle_deg: 50\n  max_normal_angle_deg_per_level: [180, 90]\n", "a.yaml"));
  EXPECT_EQ (angled.maxNormalAngleDeg (0), 180.0);
  EXPECT_EQ (angled.maxNormalAngleDeg (1), 90.0);
  EXPECT_EQ (angled.maxNormalAngleDeg (2), 50.0);
  EXPECT_EQ (angled.maxNormalAngleDeg (-1), 50.0);  // a fit's final search
  EXPECT_THROW (loadFittingOptions (LaunchConfig::parse ("fit:\n  max_normal_angle_deg_per_level: [180, 0]\n", "z.yaml")),
                FileError);
  EXPECT_THROW (loadFittingOptions (LaunchConfig::parse ("fit:\n  max_normal_angle_deg_per_level: [181]\n", "z.yaml")),
                FileError);
  // An integer beyond int's range is refused, naming the key, instead of wrapping round (4294967297 would be 1).
  try {
    loadFittingOptions (LaunchConfig::parse ("fit:\n  max_solver_iterations: 4294967297\n", "w.yaml"));
    ADD_FAILURE () << "an out-of-range integer was accepted";
  }
  catch (const FileError& error) {
    EXPECT_NE (std::string (error.what ()).find ("fit.max_solver_iterations"), std::string::npos) << error.what ();
    EXPECT_NE (std::string (error.what ()).find ("w.yaml"), std::string::npos) << error.what ();
  }
  EXPECT_THROW (loadFittingOptions (LaunchConfig::parse ("fit:\n  threads: 4294967298\n", "t.yaml")), FileError);
  EXPECT_EQ (loadFittingOptions (LaunchConfig::parse ("fit:\n  active_set_iterations: 4\n", "a.yaml")).active_set_iterations, 4);
  EXPECT_THROW (loadFittingOptions (LaunchConfig::parse ("fit:\n  active_set_iterations: -1\n", "a.yaml")), FileError);
}

TEST (FittingOptions, TheShippedLaunchConfigsLoad)
{
  const FittingOptions fit_static = loadFittingOptions (LaunchConfig::load (MLW_SOURCE_DIR "/launch_configs/fit_static.yaml"));
  const FittingOptions fit_smooth = loadFittingOptions (LaunchConfig::load (MLW_SOURCE_DIR "/launch_configs/fit_smooth.yaml"));
  EXPECT_EQ (fit_static.smoothing_weight, 0.0);
  EXPECT_EQ (fit_smooth.smoothing_weight, 100.0);
  EXPECT_EQ (fit_static.surface_passes, (std::vector<int> {6, 5, 4, 5, 2, 1}));
  EXPECT_EQ (fit_static.vertexSamplingLevels (2), 2);
  EXPECT_EQ (fit_static.vertexSamplingLevels (3), 1);
  EXPECT_EQ (fit_static.vertexSamplingLevels (4), 2);
  EXPECT_EQ (fit_static.max_correspondence_distance, 10.0);
  EXPECT_EQ (fit_static.landmark_box_half_width, 1.0);
  // fit_static.yaml is the calibrated fit that recommendedFittingOptions () gives in code; fit_paper.yaml the
  // paper's constants, FittingOptions' own defaults.
  const FittingOptions recommended = recommendedFittingOptions ();
  EXPECT_EQ (fit_static.surface_box_half_width, recommended.surface_box_half_width);
  EXPECT_EQ (fit_static.surface_landmark_weight, recommended.surface_landmark_weight);
  EXPECT_EQ (fit_static.similarity_refinement_last_level, recommended.similarity_refinement_last_level);
  EXPECT_EQ (fit_static.scale_prior_sigma, recommended.scale_prior_sigma);
  EXPECT_EQ (fit_static.surface_loss, recommended.surface_loss);
  EXPECT_EQ (fit_static.surface_passes, recommended.surface_passes);
  EXPECT_EQ (fit_static.vertex_sampling_levels_per_level, recommended.vertex_sampling_levels_per_level);
  EXPECT_EQ (fit_static.solver_function_tolerance, recommended.solver_function_tolerance);
  EXPECT_EQ (fit_static.max_normal_angle_deg, recommended.max_normal_angle_deg);
  EXPECT_EQ (fit_static.max_normal_angle_deg_per_level, recommended.max_normal_angle_deg_per_level);
  EXPECT_EQ (fit_static.maxNormalAngleDeg (1), 180.0);
  EXPECT_EQ (fit_static.maxNormalAngleDeg (2), 50.0);
  EXPECT_EQ (fit_smooth.surface_box_half_width, recommended.surface_box_half_width);
  EXPECT_EQ (fit_smooth.similarity_refinement_last_level, recommended.similarity_refinement_last_level);
  // The smoothed fit solves in active-set rounds; the static fit, tracking and the paper's constants in one solve.
  EXPECT_EQ (fit_smooth.active_set_iterations, 3);
  EXPECT_EQ (fit_smooth.solver_function_tolerance, 1e-3);
  EXPECT_EQ (fit_static.active_set_iterations, 0);
  const FittingOptions fit_paper = loadFittingOptions (LaunchConfig::load (MLW_SOURCE_DIR "/launch_configs/fit_paper.yaml"));
  const FittingOptions paper;
  EXPECT_EQ (fit_paper.surface_box_half_width, 0.5);
  EXPECT_EQ (fit_paper.surface_box_half_width, paper.surface_box_half_width);
  EXPECT_EQ (fit_paper.similarity_refinement_last_level, -1);
  EXPECT_EQ (fit_paper.surface_landmark_weight, paper.surface_landmark_weight);
  EXPECT_EQ (fit_paper.scale_prior_sigma, paper.scale_prior_sigma);
}

} // namespace
