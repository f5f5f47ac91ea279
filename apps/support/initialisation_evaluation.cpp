#include "initialisation_evaluation.h"
#include "app_support.h"
#include "fit_support.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/fit_evaluation.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/fitting/scan_fit.h>
#include <pcl/mlwave/fitting/similarity_estimation.h>
#include <pcl/mlwave/io/csv.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>
#include <pcl/mlwave/common/launch_config.h>
#include <pcl/mlwave/template/occlusion.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <Eigen/LU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

using namespace pcl::mlwave;
namespace fs = std::filesystem;

namespace mlw_app {

namespace {

struct Entry
{
  std::string scan, landmarks, ground_truth, true_landmarks, occlusion;
  SimilarityTransform pose;  ///< true model -> scan similarity, scan frame in mm
};

/** The set's coordinate unit, from generation.yaml's "unit:" line (mm when absent: sets made before the option). */
LengthUnit
setUnit (const fs::path& set)
{
  const fs::path path = set / "generation.yaml";
  if (!fs::exists (path))
    return LengthUnit::Millimetre;
  std::istringstream in (readFileBytes (path.string ()));
  std::string line;
  while (std::getline (in, line))
    if (line.rfind ("unit: ", 0) == 0)
      return parseLengthUnit (line.substr (6));
  return LengthUnit::Millimetre;
}

std::vector<Entry>
loadEntries (const fs::path& set, LengthUnit unit)
{
  const std::string path = (set / "manifest.csv").string ();
  std::istringstream in (readFileBytes (path));
  std::string line;
  if (!std::getline (in, line))
    throw FileError (path, "empty manifest");
  const std::vector<std::string> header = splitCsvRow (line, path, 1);
  const auto column = [&] (const std::string& name) {
    const auto found = std::find (header.begin (), header.end (), name);
    if (found == header.end ())
      throw FileError (path, "no column '" + name + "' (not a `mlw_synth scans` manifest?)");
    return static_cast<std::size_t> (found - header.begin ());
  };
  const std::size_t scan = column ("scan"), landmarks = column ("landmarks"), truth = column ("ground_truth"),
                    occlusion = column ("occlusion"), m00 = column ("m00");
  std::vector<Entry> entries;
  std::size_t number = 1;
  while (std::getline (in, line)) {
    ++number;
    if (line.empty ())
      continue;
    const std::vector<std::string> fields = splitCsvRow (line, path, number);
    if (fields.size () < header.size ())
      throw FileError::atLine (path, number, "expected " + std::to_string (header.size ()) + " fields");
    Entry entry;
    entry.scan = (set / fields[scan]).string ();
    entry.landmarks = (set / fields[landmarks]).string ();
    entry.ground_truth = (set / fields[truth]).string ();
    entry.occlusion = fields[occlusion];
    const std::string stem = fields[truth].substr (0, fields[truth].size () - std::string ("_gt.obj").size ());
    entry.true_landmarks = (set / (stem + "_gt.lm3")).string ();
    Eigen::Matrix<double, 3, 4> pose;
    try {
      for (int k = 0; k < 12; ++k)
        pose (k / 4, k % 4) = std::stod (fields[m00 + static_cast<std::size_t> (k)]) * millimetresPer (unit);
    }
    catch (const std::exception&) {
      throw FileError::atLine (path, number, "bad pose matrix");
    }
    const Eigen::Matrix3d linear = pose.leftCols<3> ();
    entry.pose.scale = std::cbrt (linear.determinant ());
    entry.pose.rotation = linear / entry.pose.scale;
    entry.pose.translation = pose.col (3);
    entries.push_back (std::move (entry));
  }
  return entries;
}

struct Pool
{
  std::vector<double> truth;  ///< ground-truth errors of evaluated vertices
  std::vector<double> head_rotation_errors, rotation_errors, scale_errors, initial_rotation_errors;
  std::map<std::string, std::vector<double>> landmark_errors;
  int scans = 0, failed = 0, no_face = 0;
};

std::string
fixed (double value, int precision)
{
  std::ostringstream out;
  out << std::fixed << std::setprecision (precision) << value;
  return out.str ();
}

double
maximum (const std::vector<double>& values)
{
  return values.empty () ? std::nan ("") : *std::max_element (values.begin (), values.end ());
}

/** Landmarks that move with the jaw and lips: left out of the head's rotation, as head-pose estimation does. */
bool
movesWithExpression (const std::string& name)
{
  return name.rfind ("mouth_", 0) == 0 || name.find ("_lip_") != std::string::npos || name.rfind ("chin", 0) == 0;
}

/** The rotation (degrees) of the rigid motion that best lays \a placed onto \a exact over their common landmarks of
  * the upper face (all common landmarks where fewer than 4 of those are visible): how far a placed face is turned from the true face, by anatomy. A fit splits its pose between its
  * similarity and its shape (the coarse coefficients can tilt the face a few degrees), and the true face is itself
  * tilted against the mean face, so neither the similarity nor the manifest's pose alone is the head's pose. NaN
  * with fewer than 4 common landmarks or collinear ones. */
double
headRotationError (const LandmarkSet& placed, const LandmarkSet& exact)
{
  LandmarkSet used;
  // Where an occluder hides the upper face (a hand over an eye leaves 3 of its landmarks), the lower face joins.
  for (const bool upper_face_only : {true, false}) {
    used = LandmarkSet ();
    for (const Landmark& landmark : placed)
      if (exact.contains (landmark.name) && (!upper_face_only || !movesWithExpression (landmark.name)))
        used.add (landmark);
    if (used.size () >= 4)
      break;
  }
  if (used.size () < 4)
    return std::nan ("");
  try {
    return rotationAngleDeg (SimilarityEstimation::estimateRigid (used, exact).transform.rotation,
                             Eigen::Matrix3d::Identity ());
  }
  catch (const InvalidInputError&) {
    return std::nan ("");  // collinear landmarks determine no rotation
  }
}

/** \a landmarks (model frame) carried by \a pose. */
LandmarkSet
posed (const LandmarkSet& landmarks, const SimilarityTransform& pose)
{
  LandmarkSet out;
  for (const Landmark& landmark : landmarks)
    out.add (landmark.name, pose.apply (landmark.position));
  return out;
}

} // namespace

std::string
runInitialisationEvaluation (const InitialisationEvaluationArguments& arguments,
                             const std::function<void (const std::string&)>& log)
{
  const std::string model_path = arguments.model.empty () ? dataFile ("models/default.mlw.gz") : arguments.model;
  const auto model = std::make_shared<const MultilinearWaveletModel> (loadModel (model_path));
  const std::string config = fs::exists (arguments.config) ? arguments.config
                                                           : dataFile ("launch_configs/" + arguments.config);
  const LaunchConfig launch_config = LaunchConfig::load (config);
  FittingOptions options = loadFittingOptions (launch_config);
  options.threads = arguments.threads;
  MultilinearWaveletFitter fitter (model);
  fitter.setOptions (options);
  const FaceTemplate& face = model->getFaceTemplate ();
  const LandmarkMapping bosphorus = loadLandmarkMapping (dataFile ("launch_configs/landmarks/bosphorus.yaml"));
  AutomaticInitialisationOptions initialisation = loadAutomaticInitialisationOptions (launch_config);
  initialisation.threads = arguments.threads;
  initialisation.occlusion_retry = initialisation.occlusion_retry || arguments.occlusion_retry;
  const LandmarkSet mean_landmarks = face.landmarkPositions (model->meanShape ());

  std::ostringstream scans_csv, landmarks_csv, markdown;
  // The columns only a fit without landmarks fills: its pose search and its symmetry stage.
  const std::string search_columns =
    "initial_rotation_error_deg,initial_similarity_rotation_error_deg,initial_scale_error,mean_face_coverage,"
    "scan_coverage,runner_up_ratio,occlusion_aware,symmetry_refit,symmetry_inlier_share";
  const std::string scan_columns =
    "set,scan,method,status,below_1mm,median_mm,head_rotation_error_deg,similarity_rotation_error_deg,scale_error," +
    search_columns + ",seconds,true_face_tilt_deg";
  const auto commas = [] (const std::string& columns) {
    return static_cast<std::size_t> (std::count (columns.begin (), columns.end (), ','));
  };
  // A scan without a fit: its status, every measure empty, and the true face's tilt (the last column).
  const auto unfitted_row = [&] (const char* status, double true_face_tilt) {
    scans_csv << status << std::string (commas (scan_columns) - 3, ',') << true_face_tilt << '\n';
  };
  scans_csv << std::setprecision (9) << scan_columns << '\n';
  landmarks_csv << std::setprecision (9) << "set,scan,method,landmark,error_mm\n";
  markdown << "Methods: `landmarks`: mlw_fit with the set's (noisy) landmarks and the set's unit; `automatic`: mlw_fit "
              "without landmarks and with --unit auto (pose, unit and landmarks found from the scan"
           << (initialisation.occlusion_retry ? "; --occluded: searched again occlusion-aware where the plain search refuses"
                                          : "; the plain search alone, without --occluded")
           << "). Config: "
           << fs::path (config).filename ().string ()
           << ". % < 1 mm: ground-truth error of evaluated vertices pooled over the set (occluded scans: unoccluded region). "
              "Head rotation error: the rotation of the rigid motion that lays the fitted face's landmarks of the upper face "
              "(brows, eyes, nose; not mouth and chin, unless an occluder leaves fewer than 4 of those) onto the exact ones; similarity: the fit's similarity rotation "
              "against the manifest's pose, which also holds the true face's own tilt against the mean face and the tilt "
              "the fit's shape took; scale: the fit's similarity scale against the true one (max over the set); initial: "
              "the head rotation error of the automatic initialisation alone (the mean face's landmarks under its pose). "
              "Landmarks: the fitted face's template landmarks against the "
              "exact ones (STEM_gt.lm3).\n\n";

  for (const std::string& set_dir : arguments.sets) {
    const fs::path set (set_dir);
    const std::string set_name = set.filename ().empty () ? set.parent_path ().filename ().string () : set.filename ().string ();
    const LengthUnit unit = setUnit (set);
    std::vector<Entry> entries = loadEntries (set, unit);
    if (arguments.count > 0 && static_cast<int> (entries.size ()) > arguments.count)
      entries.resize (static_cast<std::size_t> (arguments.count));
    std::map<std::string, Pool> pools;
    for (const Entry& entry : entries) {
      Mesh truth_mesh = loadMesh (entry.ground_truth, unit);
      truth_mesh.convertTo (LengthUnit::Millimetre);
      const TriangleMeshSearch truth_search (truth_mesh);
      LandmarkSet exact;
      if (fs::exists (entry.true_landmarks)) {
        exact = bosphorus.apply (loadLandmarks (entry.true_landmarks, unit), UnmappedLandmarks::Skip);
        exact.convertTo (LengthUnit::Millimetre);
      }
      std::vector<std::uint8_t> region;
      if (!entry.occlusion.empty () && entry.occlusion != "none")
        region = face.regionMask (FaceTemplate::unoccludedRegionName (parseOcclusion (entry.occlusion)));
      const std::string scan_name = fs::path (entry.scan).stem ().string ();
      // The head rotation error of the mean face at the manifest's pose: the true face's own tilt against the mean
      // face, which a fit's similarity holds beside the head's pose.
      const double true_face_tilt = headRotationError (posed (mean_landmarks, entry.pose), exact);
      for (const std::string method : {"landmarks", "automatic"}) {
        Pool& pool = pools[method];
        ++pool.scans;
        ScanFlags flags;
        flags.scan = entry.scan;
        const bool automatic = method == std::string ("automatic");
        flags.landmarks = automatic ? std::string () : entry.landmarks;
        flags.unit = automatic ? "auto" : toString (unit);
        scans_csv << set_name << ',' << scan_name << ',' << method << ',';
        const auto start = std::chrono::steady_clock::now ();
        try {
          const ScanInput input = loadScanInput (flags, *model);
          const FittingTarget target = FittingTarget::fromMesh (input.scan);
          // As mlw_fit: the landmark-free fit is fitScan's (pose search, fit, symmetry stage).
          const ScanFit scan_fit =
            fitScan (fitter, target, automatic ? std::nullopt : std::optional<LandmarkSet> (input.landmarks), initialisation);
          const std::optional<AutomaticInitialisation>& found = scan_fit.initialisation;
          const FitResult& result = scan_fit.result;
          const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
          const TriangleMeshSearch scan_search (input.scan);
          const FitErrors errors = measureFitErrors (face, result, truth_search, scan_search, region);
          const std::vector<double> truth = selectErrors (errors.ground_truth_error, errors.evaluated);
          const ErrorSummary summary = summariseErrors (truth);
          pool.truth.insert (pool.truth.end (), truth.begin (), truth.end ());
          const LandmarkSet detected = exact.empty () ? LandmarkSet () : fitter.modelLandmarks (result.fitted_vertices, exact);
          const double head_rotation_error = headRotationError (detected, exact);
          const double rotation_error = rotationAngleDeg (result.similarity.rotation, entry.pose.rotation);
          const double scale_error = result.similarity.scale / entry.pose.scale - 1.0;
          if (!std::isnan (head_rotation_error))
            pool.head_rotation_errors.push_back (head_rotation_error);
          pool.rotation_errors.push_back (rotation_error);
          pool.scale_errors.push_back (std::abs (scale_error));
          scans_csv << "ok," << summary.below_1mm << ',' << summary.median << ',' << head_rotation_error << ','
                    << rotation_error << ',' << scale_error << ',';
          double initial = std::nan ("");
          if (found) {
            initial = headRotationError (posed (mean_landmarks, found->similarity), exact);
            if (!std::isnan (initial))
              pool.initial_rotation_errors.push_back (initial);
            scans_csv << initial << ',' << rotationAngleDeg (found->similarity.rotation, entry.pose.rotation) << ','
                      << found->similarity.scale / entry.pose.scale - 1.0 << ',' << found->coverage << ','
                      << found->scan_coverage << ',' << found->runner_up_ratio << ',' << int (found->occlusion_aware) << ',';
            if (scan_fit.symmetry)
              scans_csv << int (scan_fit.symmetry->refit) << ',' << scan_fit.symmetry->plane.inlier_share;
            else
              scans_csv << ',';
          }
          else
            scans_csv << std::string (commas (search_columns), ',');  // the search's columns empty
          scans_csv << ',' << seconds << ',' << true_face_tilt << '\n';
          for (const Landmark& landmark : detected) {
            const double error = (landmark.position - exact.find (landmark.name)->position).norm ();
            pool.landmark_errors[landmark.name].push_back (error);
            landmarks_csv << set_name << ',' << scan_name << ',' << method << ',' << landmark.name << ',' << error << '\n';
          }
          log (set_name + "/" + scan_name + " " + method + ": " + fixed (100.0 * summary.below_1mm, 1) + " % < 1 mm, head rotation " +
               fixed (head_rotation_error, 2) + " deg (similarity " + fixed (rotation_error, 2) + "), scale " + fixed (100.0 * scale_error, 2) + " %" +
               (found ? ", initial rotation " + fixed (initial, 2) + " deg" +
                          (found->occlusion_aware ? " (occlusion-aware)" : "") +
                          (scan_fit.symmetry ? "; symmetry " + scan_fit.symmetry->outcome : std::string ())
                      : std::string ()) +
               ", " + fixed (seconds, 1) + " s");
        }
        catch (const NoFaceError& error) {
          ++pool.no_face;
          unfitted_row ("no_face", true_face_tilt);
          log (set_name + "/" + scan_name + " " + method + ": no face: " + error.what ());
        }
        catch (const MlwException& error) {
          ++pool.failed;
          unfitted_row ("failed", true_face_tilt);
          log (set_name + "/" + scan_name + " " + method + ": failed: " + error.what ());
        }
      }
    }

    markdown << "## " << set_name << " (" << entries.size () << " scans, " << toString (unit) << ", " << set.string ()
             << ")\n\n| method | % < 1 mm (ground truth) | median (mm) | head rotation error: max (deg) | "
                "similarity vs manifest: max (deg) | scale error: max (%) | initial rotation error: max (deg) | "
                "no face / failed |\n|---|---|---|---|---|---|---|---|\n";
    for (const std::string method : {"landmarks", "automatic"}) {
      const Pool& pool = pools[method];
      const ErrorSummary summary = summariseErrors (pool.truth);
      markdown << "| " << method << " | " << fixed (100.0 * summary.below_1mm, 1) << " | " << fixed (summary.median, 3) << " | "
               << (pool.head_rotation_errors.empty () ? std::string ("-") : fixed (maximum (pool.head_rotation_errors), 2))
               << " | " << fixed (maximum (pool.rotation_errors), 2)
               << " | " << fixed (100.0 * maximum (pool.scale_errors), 2) << " | "
               << (pool.initial_rotation_errors.empty () ? std::string ("-") : fixed (maximum (pool.initial_rotation_errors), 2))
               << " | " << pool.no_face << " / " << pool.failed << " |\n";
    }
    if (!pools["automatic"].landmark_errors.empty ()) {
      markdown << "\nLandmark error (mm) against the exact landmarks: mean / max over the set.\n\n"
                  "| landmark | landmarks: mean | landmarks: max | automatic: mean | automatic: max |\n|---|---|---|---|---|\n";
      std::vector<double> all_landmarked, all_automatic;
      for (const Landmark& landmark : face.landmarkPositions (model->meanShape ())) {
        const auto& a = pools["landmarks"].landmark_errors[landmark.name];
        const auto& b = pools["automatic"].landmark_errors[landmark.name];
        if (a.empty () && b.empty ())
          continue;
        all_landmarked.insert (all_landmarked.end (), a.begin (), a.end ());
        all_automatic.insert (all_automatic.end (), b.begin (), b.end ());
        markdown << "| " << landmark.name << " | " << fixed (summariseErrors (a).mean, 2) << " | " << fixed (maximum (a), 2)
                 << " | " << fixed (summariseErrors (b).mean, 2) << " | " << fixed (maximum (b), 2) << " |\n";
      }
      markdown << "| **all** | " << fixed (summariseErrors (all_landmarked).mean, 2) << " | " << fixed (maximum (all_landmarked), 2)
               << " | " << fixed (summariseErrors (all_automatic).mean, 2) << " | " << fixed (maximum (all_automatic), 2)
               << " |\n";
    }
    markdown << "\n";
  }
  fs::create_directories (arguments.output);
  const fs::path out (arguments.output);
  writeFileAtomically ((out / "init_scans.csv").string (), scans_csv.str ());
  writeFileAtomically ((out / "init_landmarks.csv").string (), landmarks_csv.str ());
  writeFileAtomically ((out / "init_summary.md").string (), markdown.str ());
  return markdown.str ();
}

} // namespace mlw_app
