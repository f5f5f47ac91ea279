#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/fit_evaluation.h>
#include <pcl/mlwave/common/statistics.h>
#include "fitting_support.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace pcl {
namespace mlwave {

FitErrors
measureFitErrors (const FaceTemplate& face, const FitResult& fit, const TriangleMeshSearch& ground_truth,
                  const TriangleMeshSearch& scan, const std::vector<std::uint8_t>& region)
{
  const Eigen::Index n = face.numVertices ();
  if (fit.fitted_vertices.cols () != n || fit.vertex_has_correspondence.size () != static_cast<std::size_t> (n))
    throw InvalidInputError ("fit evaluation: the fit has " + std::to_string (fit.fitted_vertices.cols ()) +
                             " vertices, the template " + std::to_string (n));
  if (!region.empty () && region.size () != static_cast<std::size_t> (n))
    throw InvalidInputError ("fit evaluation: the region has " + std::to_string (region.size ()) + " flags for " +
                             std::to_string (n) + " vertices");
  FitErrors errors;
  errors.evaluated.assign (static_cast<std::size_t> (n), 0);
  errors.evaluated_all.assign (static_cast<std::size_t> (n), 0);
  errors.evaluated_with_data.assign (static_cast<std::size_t> (n), 0);
  errors.detail = face.findRegion (FaceTemplate::kCharacteristicDetailRegion)
                    ? face.regionMask (FaceTemplate::kCharacteristicDetailRegion)
                    : std::vector<std::uint8_t> (static_cast<std::size_t> (n), 0);
  std::vector<Eigen::Index> chosen;
  for (Eigen::Index g = 0; g < n; ++g) {
    const auto k = static_cast<std::size_t> (g);
    if (face.isMasked (g) || (!region.empty () && !region[k]))
      continue;
    errors.evaluated_all[k] = 1;
    errors.evaluated[k] = fit.vertex_has_correspondence[k] ? 1 : 0;
    chosen.push_back (g);
  }
  Eigen::Matrix3Xd queries (3, static_cast<Eigen::Index> (chosen.size ()));
  for (std::size_t i = 0; i < chosen.size (); ++i)
    queries.col (static_cast<Eigen::Index> (i)) = fit.fitted_vertices.col (chosen[i]);
  const Eigen::VectorXd to_truth = ground_truth.distances (queries);
  const Eigen::VectorXd to_scan = scan.distances (queries);
  Eigen::Matrix3Xd feet (3, queries.cols ());  // each vertex's closest point on the true surface
  for (Eigen::Index i = 0; i < queries.cols (); ++i)
    feet.col (i) = ground_truth.closestPoint (queries.col (i)).point;
  const Eigen::VectorXd feet_to_scan = scan.distances (feet);
  for (std::size_t i = 0; i < chosen.size (); ++i)
    errors.evaluated_with_data[static_cast<std::size_t> (chosen[i])] =
      feet_to_scan[static_cast<Eigen::Index> (i)] <= FitErrors::kTrueDataRadius ? 1 : 0;
  const double nan = std::numeric_limits<double>::quiet_NaN ();
  errors.ground_truth_error.setConstant (n, nan);
  errors.data_distance.setConstant (n, nan);
  for (std::size_t i = 0; i < chosen.size (); ++i) {
    errors.ground_truth_error[chosen[i]] = to_truth[static_cast<Eigen::Index> (i)];
    if (errors.evaluated[static_cast<std::size_t> (chosen[i])])
      errors.data_distance[chosen[i]] = to_scan[static_cast<Eigen::Index> (i)];
  }
  return errors;
}

std::vector<std::uint8_t>
surfaceCorrespondenceFlags (const FaceTemplate& face, const Eigen::Matrix3Xd& fitted, const FittingTarget& target,
                            const FittingOptions& options)
{
  if (fitted.cols () != face.numVertices ())
    throw InvalidInputError ("surface correspondences: the shape has " + std::to_string (fitted.cols ()) +
                             " vertices, the template " + std::to_string (face.numVertices ()));
  const fitting_detail::Correspondences found = fitting_detail::findCorrespondences (face, fitted, target, options);
  std::vector<std::uint8_t> flags (found.index.size (), 0);
  for (std::size_t g = 0; g < flags.size (); ++g)
    flags[g] = found.index[g] >= 0 ? 1 : 0;
  return flags;
}

ErrorSummary
summariseErrors (std::vector<double> values)
{
  values.erase (std::remove_if (values.begin (), values.end (), [] (double v) { return std::isnan (v); }), values.end ());
  ErrorSummary summary;
  summary.count = static_cast<int> (values.size ());
  if (values.empty ()) {
    summary.median = summary.mean = summary.rms = summary.below_1mm = std::numeric_limits<double>::quiet_NaN ();
    return summary;
  }
  summary.median = median (values);
  double sum = 0.0, squared = 0.0;
  int below = 0;
  for (double v : values) {
    sum += v;
    squared += v * v;
    below += v < 1.0 ? 1 : 0;
  }
  summary.mean = sum / static_cast<double> (values.size ());
  summary.rms = std::sqrt (squared / static_cast<double> (values.size ()));
  summary.below_1mm = static_cast<double> (below) / static_cast<double> (values.size ());
  return summary;
}

std::vector<double>
selectErrors (const Eigen::VectorXd& values, const std::vector<std::uint8_t>& selection, const std::vector<std::uint8_t>* also)
{
  if (selection.size () != static_cast<std::size_t> (values.size ()) || (also && also->size () != selection.size ()))
    throw InvalidInputError ("selectErrors: sizes disagree");
  std::vector<double> out;
  for (std::size_t g = 0; g < selection.size (); ++g)
    if (selection[g] && (!also || (*also)[g]))
      out.push_back (values[static_cast<Eigen::Index> (g)]);
  return out;
}

std::vector<double>
cumulativeErrorCurve (const std::vector<double>& values, const std::vector<double>& thresholds)
{
  std::vector<double> sorted;
  for (double v : values)
    if (!std::isnan (v))
      sorted.push_back (v);
  std::sort (sorted.begin (), sorted.end ());
  std::vector<double> curve;
  for (double x : thresholds) {
    const auto below = std::lower_bound (sorted.begin (), sorted.end (), x) - sorted.begin ();
    curve.push_back (sorted.empty () ? 0.0 : static_cast<double> (below) / static_cast<double> (sorted.size ()));
  }
  return curve;
}

std::string
formatFitErrorsCsv (const FitErrors& errors)
{
  std::ostringstream out;
  out.precision (9);
  out << "vertex,evaluated,evaluated_all,evaluated_with_data,detail,ground_truth_mm,data_mm\n";
  const auto field = [&] (double v) {
    if (!std::isnan (v))
      out << v;
  };
  for (Eigen::Index g = 0; g < errors.ground_truth_error.size (); ++g) {
    const auto k = static_cast<std::size_t> (g);
    out << g << ',' << int (errors.evaluated[k]) << ',' << int (errors.evaluated_all[k]) << ','
        << int (errors.evaluated_with_data.empty () ? 0 : errors.evaluated_with_data[k]) << ',' << int (errors.detail[k])
        << ',';
    field (errors.ground_truth_error[g]);
    out << ',';
    field (errors.data_distance[g]);
    out << '\n';
  }
  return out.str ();
}

} // namespace mlwave
} // namespace pcl
