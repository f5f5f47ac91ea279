#include <pcl/mlwave/fitting/scan_fit.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pcl {
namespace mlwave {

namespace {

/** A redone fit that turns the face by more than this (degrees) or pairs fewer vertices than this share of the first
  * fit's is a wrong turn (landmarks placed behind an occluder), not a correction: the corrections measured turned
  * the pose by 0.3 to 6.8 degrees with 95 to 102 % of the first fit's pairs (tuning and unseen sets); the one refit
  * refused, from a plane measured 60 mm about the nose tip under a hand over an eye, turned it by 10.7. */
constexpr double kMaxRefitTurnDeg = 10.0;
constexpr double kMinRefitPairedShare = 0.9;

std::size_t
pairedVertices (const FitResult& fit)
{
  return static_cast<std::size_t> (
    std::count_if (fit.vertex_has_correspondence.begin (), fit.vertex_has_correspondence.end (), [] (std::uint8_t f) { return f != 0; }));
}

} // namespace

SymmetryStage
refitBySymmetry (const MultilinearWaveletFitter& fitter, const FittingTarget& target, FitResult& fit,
                 const AutomaticInitialisationOptions& options)
{
  SymmetryStage stage;
  // Every template landmark on the fitted face; the plane and the symmetric set read the upper face's.
  const LandmarkSet fitted = fitter.getModel ().getFaceTemplate ().landmarkPositions (fit.fitted_vertices);
  SymmetryPlaneOptions plane_options = options.symmetry;
  plane_options.threads = fitter.getOptions ().threads;
  std::ostringstream outcome;
  outcome.precision (3);
  try {
    stage.plane = estimateSymmetryPlane (target, fitted, plane_options);
  }
  catch (const InvalidInputError& error) {
    stage.outcome = std::string ("kept: ") + error.what ();
    return stage;
  }
  outcome << "plane turned " << stage.plane.turn_deg << " deg, " << 100.0 * stage.plane.inlier_share
          << " % of the mirror image matched";
  if (!stage.plane.trusted) {
    stage.outcome = "kept: " + outcome.str () + " (under " +
                    std::to_string (int (std::lround (100.0 * options.symmetry.min_inlier_share))) +
                    " %: the face is not symmetric there, e.g. under a hand)";
    return stage;
  }
  // Landmarks an occluder hides would pull the face onto it.
  const double limit2 = options.residual_truncation * options.residual_truncation;
  for (const Landmark& landmark : symmetricLandmarks (fitted, stage.plane))
    if (target.nearest (landmark.position).squared_distance <= limit2)
      stage.landmarks.add (landmark);
  if (stage.landmarks.size () < 4) {
    stage.outcome = "kept: " + outcome.str () + ", but only " + std::to_string (stage.landmarks.size ()) +
                    " symmetric landmarks lie on the scan";
    return stage;
  }
  FitResult refit;
  try {
    refit = fitter.fit (target, stage.landmarks);
  }
  catch (const MlwException& error) {  // the first fit stands; a refit that cannot run is no reason to fail it
    stage.outcome = "kept: " + outcome.str () + ", but the refit failed: " + error.what ();
    return stage;
  }
  const double turn = rotationAngleDeg (refit.similarity.rotation, fit.similarity.rotation);
  const std::size_t paired = pairedVertices (refit);
  const std::size_t paired_before = pairedVertices (fit);
  outcome << "; the refit turned the pose by " << turn << " deg and pairs " << paired << " vertices (" << paired_before
          << " before)";
  if (!(turn <= kMaxRefitTurnDeg) ||  // NaN: no rotation to trust
      static_cast<double> (paired) < kMinRefitPairedShare * static_cast<double> (paired_before)) {
    stage.outcome = "kept: " + outcome.str ();
    fit.report.total_seconds += refit.report.total_seconds;
    return stage;
  }
  refit.report.total_seconds += fit.report.total_seconds;
  fit = std::move (refit);
  stage.refit = true;
  stage.outcome = "refit: " + outcome.str ();
  return stage;
}

ScanFit
fitScan (const MultilinearWaveletFitter& fitter, const FittingTarget& target, const std::optional<LandmarkSet>& landmarks,
         AutomaticInitialisationOptions options)
{
  ScanFit out;
  if (landmarks) {
    out.result = fitter.fit (target, *landmarks);
    out.reported_landmarks = *landmarks;
    return out;
  }
  options.threads = fitter.getOptions ().threads;
  out.initialisation = initialisePoseAutomatically (fitter.getModel (), target, options);
  FittingStart start;
  start.similarity = out.initialisation->similarity;
  start.run_initialisation = false;  // the landmark stage has nothing to fit
  out.result = fitter.fit (target, LandmarkSet (), start);
  if (options.symmetry_refinement)
    out.symmetry = refitBySymmetry (fitter, target, out.result, options);
  out.reported_landmarks = out.initialisation->landmarks;
  return out;
}

} // namespace mlwave
} // namespace pcl
