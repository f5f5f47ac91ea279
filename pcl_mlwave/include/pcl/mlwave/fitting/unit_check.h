#pragma once

#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/common/units.h>

#include <optional>

namespace pcl {
namespace mlwave {

/** \brief What the landmark spread says about a scan's unit. */
struct UnitCheck
{
  /** RMS distance of the data landmarks from their centroid over that of the same-named model landmarks
    * (about 1 for a scan in the model's unit, 0.1 for centimetres, 0.001 for metres). 0: undetermined. */
  double spread_ratio = 0.0;
  /** Set when the ratio is far from 1 and close to a known unit's: the unit the scan is probably in. */
  std::optional<LengthUnit> likely_unit;
};

/** \brief Compares the landmark spreads of \a data (read as mm) and \a model (mm) over their common names;
  * needs 3 common landmarks. Faces differ in size by far less than the factor 2 that separates "about 1"
  * from a wrong unit, so the check does not trip on real faces. */
UnitCheck
checkLandmarkUnits (const LandmarkSet& model, const LandmarkSet& data);

} // namespace mlwave
} // namespace pcl
