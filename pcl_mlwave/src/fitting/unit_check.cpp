#include <pcl/mlwave/fitting/unit_check.h>

#include <Eigen/Core>

#include <cmath>
#include <vector>

namespace pcl {
namespace mlwave {

namespace {

double
rmsSpread (const std::vector<Eigen::Vector3d>& points)
{
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  for (const Eigen::Vector3d& p : points)
    centroid += p;
  centroid /= static_cast<double> (points.size ());
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points)
    sum += (p - centroid).squaredNorm ();
  return std::sqrt (sum / static_cast<double> (points.size ()));
}

} // namespace

UnitCheck
checkLandmarkUnits (const LandmarkSet& model, const LandmarkSet& data)
{
  std::vector<Eigen::Vector3d> model_points, data_points;
  for (const Landmark& landmark : data)
    if (const Landmark* match = model.find (landmark.name)) {
      model_points.push_back (match->position);
      data_points.push_back (landmark.position);
    }
  UnitCheck check;
  if (model_points.size () < 3)
    return check;
  const double model_spread = rmsSpread (model_points);
  if (!(model_spread > 0.0))
    return check;
  check.spread_ratio = rmsSpread (data_points) / model_spread;
  if (check.spread_ratio > 0.5 && check.spread_ratio < 2.0)
    return check;
  // Within a factor 2 of a unit's ratio (log distance below log 2): that unit.
  for (LengthUnit unit : {LengthUnit::Centimetre, LengthUnit::Metre}) {
    const double expected = 1.0 / millimetresPer (unit);
    if (std::abs (std::log (check.spread_ratio / expected)) < std::log (2.0))
      check.likely_unit = unit;
  }
  return check;
}

} // namespace mlwave
} // namespace pcl
