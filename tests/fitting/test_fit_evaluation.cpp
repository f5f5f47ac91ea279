#include "fitting/baseline_support.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/fit_evaluation.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

using namespace pcl::mlwave;
using namespace fitting_test;

namespace {

/** One tiny generated scan: a random face of the small model, posed; the scan carries depth noise, the ground
  * truth is the clean posed face; both triangulated template meshes. */
struct TinyScan
{
  FaceTemplate::Ptr face = landmarkedTemplate ();
  MultilinearWaveletModel::ConstPtr model;
  Mesh truth, scan;

  TinyScan ()
  {
    std::vector<std::uint8_t> mask (117, 0);
    face->setRegion (FaceTemplate::kCharacteristicDetailRegion, {40, 41, 42, 53, 54, 55, 66, 67, 68});
    model = std::make_shared<const MultilinearWaveletModel> (smallModel (face));
    Eigen::MatrixXd identity, expression;
    randomWeights (*model, 0.5, 5, identity, expression);
    const Eigen::Matrix3Xd clean = baselineSimilarity ().apply (model->synthesise (identity, expression));
    truth = face->mesh (clean);
    std::mt19937 rng (3);
    std::normal_distribution<double> noise (0.0, 0.8);
    Eigen::Matrix3Xd noisy = clean;
    for (Eigen::Index g = 0; g < noisy.cols (); ++g)
      noisy (2, g) += noise (rng);
    scan = face->mesh (noisy);
  }

  /** The reduced schedule: one surface pass per level. */
  FitResult
  fit () const
  {
    MultilinearWaveletFitter fitter (model);
    FittingOptions options;
    options.threads = 2;
    options.landmark_passes = 2;
    options.surface_passes = {1, 1, 1};
    fitter.setOptions (options);
    return fitter.fit (FittingTarget::fromMesh (scan), landmarksOn (*face, truth.vertices));
  }
};

/** Column \a name of a formatFitErrorsCsv table, NaN for empty fields. */
std::vector<double>
csvColumn (const std::string& csv, const std::string& name)
{
  std::istringstream in (csv);
  std::string line;
  std::getline (in, line);
  std::vector<std::string> header;
  std::stringstream head (line);
  for (std::string field; std::getline (head, field, ',');)
    header.push_back (field);
  const auto column = static_cast<std::size_t> (std::find (header.begin (), header.end (), name) - header.begin ());
  std::vector<double> values;
  while (std::getline (in, line)) {
    std::vector<std::string> fields;
    std::stringstream row (line);
    for (std::string field; std::getline (row, field, ',');)
      fields.push_back (field);
    if (!line.empty () && line.back () == ',')
      fields.emplace_back ();
    values.push_back (fields.at (column).empty () ? std::nan ("") : std::stod (fields.at (column)));
  }
  return values;
}

TEST (FitEvaluation, TableNumbersAgreeWithThePerVertexCsv)
{
  const TinyScan tiny;
  const FitResult fit = tiny.fit ();
  const TriangleMeshSearch truth (tiny.truth), scan (tiny.scan);
  const FitErrors errors = measureFitErrors (*tiny.face, fit, truth, scan);
  const std::string csv = formatFitErrorsCsv (errors);

  const std::vector<double> evaluated = csvColumn (csv, "evaluated"), detail = csvColumn (csv, "detail"),
                            to_truth = csvColumn (csv, "ground_truth_mm"), to_data = csvColumn (csv, "data_mm");
  ASSERT_EQ (evaluated.size (), 117u);
  int count = 0, below = 0, detail_count = 0, detail_below = 0;
  for (std::size_t g = 0; g < evaluated.size (); ++g) {
    if (evaluated[g] != 1.0) {
      EXPECT_TRUE (std::isnan (to_data[g])) << "vertex " << g;
      continue;
    }
    ++count;
    below += to_truth[g] < 1.0 ? 1 : 0;
    if (detail[g] == 1.0) {
      ++detail_count;
      detail_below += to_truth[g] < 1.0 ? 1 : 0;
    }
  }
  const ErrorSummary summary = summariseErrors (selectErrors (errors.ground_truth_error, errors.evaluated));
  const ErrorSummary detail_summary =
    summariseErrors (selectErrors (errors.ground_truth_error, errors.evaluated, &errors.detail));
  ASSERT_GT (count, 100);  // nearly every vertex finds the scan within tau
  EXPECT_EQ (summary.count, count);
  EXPECT_DOUBLE_EQ (summary.below_1mm, static_cast<double> (below) / count);
  EXPECT_EQ (detail_summary.count, 9);
  EXPECT_EQ (detail_count, 9);
  EXPECT_DOUBLE_EQ (detail_summary.below_1mm, static_cast<double> (detail_below) / detail_count);
  // The fit lies near the clean face, and the noisy scan (sigma 0.8 mm in depth) farther from it than the truth.
  EXPECT_LT (summary.median, 1.0);
  EXPECT_GT (summary.below_1mm, 0.5);
  const ErrorSummary data = summariseErrors (selectErrors (errors.data_distance, errors.evaluated));
  EXPECT_GT (data.median, 0.0);
  // The error to the truth is the exact distance to the truth surface: a truth vertex itself gives 0.
  EXPECT_NEAR (truth.distances (tiny.truth.vertices).maxCoeff (), 0.0, 1e-9);
}

TEST (FitEvaluation, TheWithDataSetIsFixedByTheScanAndTheTruthNotByTheFit)
{
  const TinyScan tiny;
  const FitResult fit = tiny.fit ();
  const TriangleMeshSearch truth (tiny.truth);
  const FitErrors errors = measureFitErrors (*tiny.face, fit, truth, TriangleMeshSearch (tiny.scan));
  int with_data = 0, all = 0;
  for (std::size_t g = 0; g < errors.evaluated_all.size (); ++g) {
    EXPECT_LE (errors.evaluated_with_data[g], errors.evaluated_all[g]) << "vertex " << g;
    with_data += errors.evaluated_with_data[g];
    all += errors.evaluated_all[g];
  }
  EXPECT_GE (with_data, all * 9 / 10) << "the scan covers the whole truth (noise 0.8 mm)";
  EXPECT_EQ (csvColumn (formatFitErrorsCsv (errors), "evaluated_with_data")[0],
             static_cast<double> (errors.evaluated_with_data[0]));

  // An occluder: half of the scan moved 10 mm off the face. Its vertices leave the set, whatever the fit paired.
  Mesh occluded = tiny.scan;
  const double middle = tiny.truth.vertices.row (0).mean ();
  for (Eigen::Index v = 0; v < occluded.vertices.cols (); ++v)
    if (tiny.truth.vertices (0, v) > middle + 5.0)
      occluded.vertices (2, v) += 10.0;
  const FitErrors shadowed = measureFitErrors (*tiny.face, fit, truth, TriangleMeshSearch (occluded));
  int kept_far = 0, kept_near = 0, far = 0;
  for (Eigen::Index g = 0; g < static_cast<Eigen::Index> (shadowed.evaluated_all.size ()); ++g) {
    const auto k = static_cast<std::size_t> (g);
    if (!shadowed.evaluated_all[k])
      continue;
    const double x = truth.closestPoint (fit.fitted_vertices.col (g)).point.x ();
    if (x > middle + 8.0) {
      ++far;
      kept_far += shadowed.evaluated_with_data[k];
    }
    else if (x < middle)
      kept_near += shadowed.evaluated_with_data[k] == errors.evaluated_with_data[k] ? 1 : 0;
  }
  ASSERT_GT (far, 5);
  EXPECT_EQ (kept_far, 0);
  EXPECT_GT (kept_near, 0);
}

TEST (FitEvaluation, ARegionRestrictsTheEvaluatedVertices)
{
  const TinyScan tiny;
  const FitResult fit = tiny.fit ();
  const TriangleMeshSearch truth (tiny.truth), scan (tiny.scan);
  std::vector<std::uint8_t> region (117, 0);
  for (int g = 0; g < 50; ++g)
    region[static_cast<std::size_t> (g)] = 1;
  const FitErrors errors = measureFitErrors (*tiny.face, fit, truth, scan, region);
  for (std::size_t g = 0; g < region.size (); ++g) {
    EXPECT_EQ (errors.evaluated_all[g], region[g]) << "vertex " << g;
    EXPECT_LE (errors.evaluated[g], errors.evaluated_all[g]);
    EXPECT_EQ (std::isnan (errors.ground_truth_error[static_cast<Eigen::Index> (g)]), region[g] == 0);
  }
  EXPECT_THROW (measureFitErrors (*tiny.face, fit, truth, scan, std::vector<std::uint8_t> (3, 1)), InvalidInputError);
}

TEST (FitEvaluation, SummaryAndCumulativeCurveOfKnownValues)
{
  const ErrorSummary summary = summariseErrors ({0.5, 2.0, std::nan (""), 0.25, 1.0});
  EXPECT_EQ (summary.count, 4);
  EXPECT_DOUBLE_EQ (summary.median, 0.75);
  EXPECT_DOUBLE_EQ (summary.mean, 0.9375);
  EXPECT_DOUBLE_EQ (summary.below_1mm, 0.5);  // 1.0 itself is not under 1 mm
  EXPECT_TRUE (std::isnan (summariseErrors ({}).median));
  const std::vector<double> curve = cumulativeErrorCurve ({0.5, 2.0, 0.25, 1.0}, {0.0, 0.3, 1.0, 1.5, 3.0});
  EXPECT_EQ (curve, (std::vector<double> {0.0, 0.25, 0.5, 0.75, 1.0}));
}

} // namespace

namespace {

TEST (FitEvaluation, SurfaceCorrespondenceFlagsFollowTauTheMaskAndTheAdaptiveGate)
{
  const TinyScan tiny;
  const FaceTemplate& face = *tiny.face;
  // The scan is the truth's vertices; the fitted shape moves every 7th vertex 4 mm off its point, one 12 mm off.
  Eigen::Matrix3Xd fitted = tiny.truth.vertices;
  std::vector<Eigen::Index> moved;
  for (Eigen::Index g = 0; g < fitted.cols (); g += 7)
    if (!face.isMasked (g)) {
      fitted (2, g) += 4.0;
      moved.push_back (g);
    }
  ASSERT_GE (moved.size (), 3u);
  fitted (2, moved.front ()) += 8.0;
  const FittingTarget target (tiny.truth.vertices);
  FittingOptions options;
  options.max_correspondence_distance = 10.0;
  const std::vector<std::uint8_t> tau_only = surfaceCorrespondenceFlags (face, fitted, target, options);
  options.correspondence_gate_factor = 3.0;
  options.correspondence_gate_floor = 2.0;  // the pairs' median is 0: the floor decides
  const std::vector<std::uint8_t> gated = surfaceCorrespondenceFlags (face, fitted, target, options);
  for (Eigen::Index g = 0; g < fitted.cols (); ++g) {
    const bool is_moved = std::find (moved.begin (), moved.end (), g) != moved.end ();
    const auto k = static_cast<std::size_t> (g);
    if (face.isMasked (g)) {
      EXPECT_EQ (tau_only[k], 0) << g;
      continue;
    }
    // Nearest points, not the vertex's own: a moved vertex may pair with a neighbour closer than its 4 mm.
    const double nearest = std::sqrt (target.nearest (Eigen::Vector3d (fitted.col (g))).squared_distance);
    EXPECT_EQ (tau_only[k], nearest <= 10.0 ? 1 : 0) << g;
    EXPECT_EQ (gated[k], nearest <= 2.0 ? 1 : 0) << g;
    if (!is_moved)
      EXPECT_EQ (gated[k], 1) << g;
  }
  EXPECT_EQ (tau_only[static_cast<std::size_t> (moved.front ())], 0);  // 12 mm: beyond tau
  int dropped_by_gate = 0;
  for (std::size_t k = 0; k < gated.size (); ++k)
    dropped_by_gate += tau_only[k] && !gated[k] ? 1 : 0;
  EXPECT_GE (dropped_by_gate, static_cast<int> (moved.size ()) / 2);
  EXPECT_THROW (surfaceCorrespondenceFlags (face, fitted.leftCols (5), target, options), InvalidInputError);
}

} // namespace
