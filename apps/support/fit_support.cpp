#include "fit_support.h"
#include "app_support.h"
#include "output_set.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/unit_check.h>
#include <pcl/mlwave/io/fit_result_io.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

using namespace pcl::mlwave;

namespace mlw_app {

void
addScanFlags (CLI::App& app, ScanFlags& flags)
{
  app.add_option ("--scan,-s", flags.scan, "scan: .bnt .wrl .obj .ply .off .stl .pcd (also .gz)")->required ();
  app.add_option ("--landmarks,-l", flags.landmarks,
                  "landmarks: Bosphorus .lm3, BU .bnd, or text 'name x y z' (optional: without them the face and its "
                  "pose are found from the scan's geometry)");
  addLandmarkMappingOption (app, flags.landmark_mapping,
                            "landmark name table (YAML; default: " + dataFile ("launch_configs/landmarks/bosphorus.yaml") +
                              " for .lm3, bu3dfe_bnd.yaml beside it for .bnd; 'none': the file uses template names)");
  app.add_option ("--unit", flags.unit, "unit of scan and landmarks: mm (default), cm, m, or auto")
    ->check (CLI::IsMember ({"mm", "cm", "m", "auto"}));
}

namespace {

bool
hasExtension (const std::string& path, const std::string& extension)
{
  return formatExtension (path) == extension;
}

} // namespace

std::string
defaultLandmarkMapping (const std::string& landmark_path)
{
  if (hasExtension (landmark_path, ".lm3"))
    return dataFile ("launch_configs/landmarks/bosphorus.yaml");
  if (hasExtension (landmark_path, ".bnd"))
    return dataFile ("launch_configs/landmarks/bu3dfe_bnd.yaml");
  return "none";
}

LandmarkSet
mapLandmarks (const LandmarkSet& landmarks, const std::string& landmark_path, const std::string& mapping,
              std::vector<std::string>* warnings)
{
  const std::string table = mapping.empty () ? defaultLandmarkMapping (landmark_path) : mapping;
  if (table == "none")
    return landmarks;
  const LandmarkMapping names = loadLandmarkMapping (table);
  std::vector<std::string> skipped;
  LandmarkSet mapped = names.apply (landmarks, UnmappedLandmarks::Skip, &skipped);
  if (warnings)
    for (const std::string& name : skipped)
      if (!names.knows (name))
        warnings->push_back (landmark_path + ": landmark '" + name + "' is not a " + names.dataset () +
                             " label of " + table + " (misspelled?); ignored");
  return mapped;
}

ScanInput
loadScanInput (const ScanFlags& flags, const MultilinearWaveletModel& model)
{
  ScanInput input;
  const LengthUnit given = flags.unit == "auto" ? LengthUnit::Millimetre : parseLengthUnit (flags.unit);
  input.scan = loadMesh (flags.scan, given);
  if (input.scan.vertices.cols () == 0)
    throw InvalidInputError (flags.scan + ": the scan has no points");
  if (input.scan.vertices.cols () < kMinimumScanPoints)
    throw InvalidInputError (flags.scan + ": " + std::to_string (input.scan.vertices.cols ()) +
                             " points; a face scan to fit needs at least " + std::to_string (kMinimumScanPoints));
  if (flags.landmarks.empty ()) {
    // No landmarks: the scan's spread against the mean face's says its unit.
    input.scan.convertTo (LengthUnit::Millimetre);
    const std::optional<LengthUnit> likely = estimateScanUnit (model, input.scan.vertices);
    if (likely && *likely != LengthUnit::Millimetre) {
      std::ostringstream message;
      message << flags.scan << ": the scan spreads like a face in " << toString (*likely) << ", not in "
              << toString (given);
      if (flags.unit == "auto") {
        input.scan.vertices *= millimetresPer (*likely);
        message << "; converted (--unit auto)";
      }
      else
        message << "; pass --unit auto if it is";
      input.warnings.push_back (message.str ());
    }
    return input;
  }
  const LandmarkSet raw = loadLandmarks (flags.landmarks, given);
  input.landmarks = mapLandmarks (raw, flags.landmarks, flags.landmark_mapping, &input.warnings);
  const std::string table = flags.landmark_mapping.empty () ? defaultLandmarkMapping (flags.landmarks) : flags.landmark_mapping;
  if (table == "none")  // template names: check them against the template
    for (const Landmark& landmark : input.landmarks)
      if (!model.getFaceTemplate ().findLandmark (landmark.name))
        input.warnings.push_back (flags.landmarks + ": landmark '" + landmark.name +
                                  "' is not a landmark of the model's template (misspelled?); ignored");
  if (input.landmarks.empty ())
    throw InvalidInputError (flags.landmarks + ": none of its " + std::to_string (raw.size ()) +
                             " landmarks maps to a template landmark (wrong --landmark-mapping?)");
  input.scan.convertTo (LengthUnit::Millimetre);
  input.landmarks.convertTo (LengthUnit::Millimetre);

  const UnitCheck check =
    checkLandmarkUnits (model.getFaceTemplate ().landmarkPositions (model.meanShape ()), input.landmarks);
  if (check.likely_unit) {
    std::ostringstream message;
    message << flags.landmarks << ": the landmarks spread " << std::setprecision (3) << check.spread_ratio
            << " times as far as the model's: the data look like " << toString (*check.likely_unit) << ", not "
            << toString (given);
    if (flags.unit == "auto") {
      const double factor = millimetresPer (*check.likely_unit);
      input.scan.vertices *= factor;
      LandmarkSet scaled;
      for (const Landmark& landmark : input.landmarks)
        scaled.add (landmark.name, landmark.position * factor, landmark.vertex_index);
      input.landmarks = scaled;
      message << "; converted (--unit auto)";
    }
    else
      message << "; pass --unit " << toString (*check.likely_unit) << " or --unit auto";
    input.warnings.push_back (message.str ());
  }
  return input;
}

void
addFitFlags (CLI::App& app, FitFlags& flags)
{
  app.add_option ("--solver", flags.solver, "level (one Ceres problem per level) or paper (each coefficient alone)")
    ->check (CLI::IsMember ({"level", "paper"}));
  app.add_option ("--smoothing", flags.smoothing_weight, "rho_S of the surface stage (overrides the config)");
  app.add_option ("--max-distance", flags.max_distance, "tau, mm: farther nearest neighbours are ignored");
  addThreadsOption (app, flags.threads);
}

FittingOptions
applyFitFlags (FittingOptions options, const FitFlags& flags)
{
  if (!flags.solver.empty ())
    options.solver = parseFittingSolver (flags.solver);
  if (flags.smoothing_weight)
    options.smoothing_weight = *flags.smoothing_weight;
  if (flags.max_distance)
    options.max_correspondence_distance = *flags.max_distance;
  if (flags.threads)
    options.threads = *flags.threads;
  options.validate ();
  return options;
}

std::string
outputBase (const std::string& path)
{
  std::string base = path;
  if (base.size () > 3 && base.compare (base.size () - 3, 3, ".gz") == 0)
    base.resize (base.size () - 3);
  const std::filesystem::path p (base);
  return p.has_extension () ? (p.parent_path () / p.stem ()).string () : base;
}

void
saveVertexDistances (const std::string& path, const FitResult& result, const FitQuality& quality, int grid_columns)
{
  std::ostringstream out;
  out << "vertex,row,col,distance_mm,correspondence\n" << std::setprecision (9);
  for (Eigen::Index g = 0; g < quality.vertex_distances.size (); ++g) {
    out << g << ',' << g / grid_columns << ',' << g % grid_columns << ',';
    if (std::isfinite (quality.vertex_distances[g]))
      out << quality.vertex_distances[g];
    out << ',' << int (result.vertex_has_correspondence[static_cast<std::size_t> (g)]) << '\n';
  }
  writeFileAtomically (path, out.str ());
}

void
saveFitReport (const std::string& path, const ScanFlags& scan, const std::string& model, const std::string& config,
               const FittingOptions& options, const FitResult& result, const FitQuality& quality,
               const std::string& pose_yaml)
{
  const FitReport& report = result.report;
  std::ostringstream out;
  out << std::setprecision (9);
  out << "# mlw_fit report\n"
      << "scan: \"" << scan.scan << "\"\nlandmarks: \"" << scan.landmarks << "\"\nmodel: \"" << model
      << "\"\nconfig: \"" << config << "\"\n"
      << "solver: " << toString (options.solver) << "\nsmoothing_weight: " << options.smoothing_weight
      << "\nmax_correspondence_distance: " << options.max_correspondence_distance << "\n"
      << "landmarks_used: " << report.landmarks_used << "\n"
      << "mirrored_landmarks_corrected: " << (report.mirrored_landmarks_corrected ? "true" : "false") << "\n"
      << "similarity:\n  scale: " << result.similarity.scale << "\n  landmark_rms_mm: " << report.similarity_landmark_rms
      << "\n"
      << "similarity_refinements: " << report.similarity_refinements << "\n"
      << "# exact distance from every unmasked fitted vertex to the scan surface (nearest point for a cloud)\n"
      << "scan_distance:\n  exact_surface: " << (quality.exact_surface ? "true" : "false")
      << "\n  vertices: " << quality.vertices << "\n  median_mm: " << quality.median_mm << "\n  mean_mm: " << quality.mean_mm
      << "\n  below_1mm: " << quality.below_1mm << "\n  beyond_tau: " << quality.beyond_tau << "\n"
      << "coverage:\n  face_with_correspondence: " << quality.face_coverage
      << "\n  near_scan_points: " << quality.near_scan_points << "\n  near_points_on_fit: " << quality.near_points_on_fit << "\n"
      << "converged: " << (report.converged () ? "true" : "false") << "\n"
      << "settled: " << (report.settled () ? "true" : "false") << "\n"
      << "seconds:\n  total: " << report.total_seconds << "\n  nearest_neighbours: " << report.correspondence_seconds
      << "\n  solve: " << report.solve_seconds << "\n"
      << "warnings:" << (report.warnings.empty () && quality.warnings.empty () ? " []\n" : "\n");
  for (const std::string& warning : report.warnings)
    out << "  - \"" << warning << "\"\n";
  for (const std::string& warning : quality.warnings)
    out << "  - \"" << warning << "\"\n";
  out << "passes:\n";
  for (const FitPassReport& pass : report.passes)
    out << "  - {stage: " << (pass.stage == FittingStage::Initialisation ? "initialisation" : "surface")
        << ", level: " << pass.level << ", pass: " << pass.pass << ", coefficients: " << pass.free_coefficients
        << ", surface_terms: " << pass.surface_terms << ", initial_cost: " << pass.initial_cost
        << ", final_cost: " << pass.final_cost << ", iterations: " << pass.iterations << ", rejected_steps: " << pass.unsuccessful_steps
        << ", converged: " << (pass.converged ? "true" : "false") << ", landmark_rms_mm: " << pass.landmark_rms
        << ", scale: " << pass.similarity_scale
        << ", seconds: " << pass.seconds << ", build_s: " << pass.build_seconds
        << ", preprocess_s: " << pass.preprocess_seconds << ", evaluation_s: " << pass.evaluation_seconds
        << ", linear_solver_s: " << pass.linear_solver_seconds << "}\n";
  out << pose_yaml;
  writeFileAtomically (path, out.str ());
}

std::vector<std::string>
fitOutputPaths (const std::string& output)
{
  const std::string base = outputBase (output);
  return {base + ".weights.txt", base + ".transform.txt", base + ".distances.csv", base + ".landmarks.txt",
          base + ".report.yaml", output};
}

void
checkFitOutputs (const std::string& output)
{
  checkMeshOutputPath (output);
  for (const std::string& path : fitOutputPaths (output))
    checkOutputPath (path);
}

FitQuality
saveFitOutputs (const std::string& output, const MultilinearWaveletFitter& fitter, const FitResult& result,
                const LandmarkSet& data_landmarks, bool model_frame, const ScanFlags& scan, const std::string& model_path,
                const std::string& config_path, const FittingOptions& options, const Mesh& scan_mesh,
                const std::function<void (const std::string&)>& moved, const std::string& pose_yaml)
{
  return saveFitOutputs (output, fitter, result, data_landmarks, model_frame, scan, model_path, config_path, options,
                         scan_mesh, FittedMeshOptions (), moved, pose_yaml);
}

FitQuality
saveFitOutputs (const std::string& output, const MultilinearWaveletFitter& fitter, const FitResult& result,
                const LandmarkSet& data_landmarks, bool model_frame, const ScanFlags& scan, const std::string& model_path,
                const std::string& config_path, const FittingOptions& options, const Mesh& scan_mesh,
                const FittedMeshOptions& mesh_options, const std::function<void (const std::string&)>& moved,
                const std::string& pose_yaml)
{
  const MultilinearWaveletModel& model = fitter.getModel ();
  const Eigen::Matrix3Xd& vertices = model_frame ? result.model_shape : result.fitted_vertices;
  const FitQuality quality =
    assessFitQuality (model.getFaceTemplate (), result, scan_mesh, options.max_correspondence_distance);
  // One set (output_set.h), in the order of fitOutputPaths: a mesh on disk means that the files beside it are of
  // its fit.
  OutputSet set (fitOutputPaths (output));
  saveFitWeights (set.staged (0), {result.identity_weights, result.expression_weights});
  saveSimilarity (set.staged (1), result.similarity);
  saveVertexDistances (set.staged (2), result, quality, model.getFaceTemplate ().grid ().cols);
  saveLandmarks (set.staged (3), fitter.modelLandmarks (vertices, data_landmarks));
  saveFitReport (set.staged (4), scan, model_path, config_path, options, result, quality, pose_yaml);
  saveFittedMesh (set.staged (5), model.getFaceTemplate (), vertices, result, quality, mesh_options);
  set.commit (moved);
  return quality;
}

namespace {
/** \a text for a double-quoted YAML scalar: backslashes and quotes escaped (an error message may hold either). */
std::string
yamlEscaped (const std::string& text)
{
  std::string out;
  for (const char c : text) {
    if (c == '"' || c == '\\')
      out += '\\';
    out += c;
  }
  return out;
}
} // namespace

std::string
poseReportYaml (const ScanFit& fit)
{
  std::ostringstream out;
  out << std::setprecision (6);
  if (!fit.initialisation)
    return "pose:\n  found_by: landmarks\n";
  const AutomaticInitialisation* automatic = &*fit.initialisation;
  out << "# the pose without landmarks: the mean face placed on the scan (automatic_initialisation.h)\n"
      << "pose:\n  found_by: automatic\n  method: \"" << yamlEscaped (automatic->method) << "\"\n"
      << "  mean_face_coverage: " << automatic->coverage << "\n  scan_coverage: " << automatic->scan_coverage
      << "\n  median_distance_mm: " << automatic->median_distance
      << "\n  robust_residual_mm2: " << automatic->robust_residual
      << "\n  close_residual_mm2: " << automatic->close_residual << "\n  runner_up_ratio: " << automatic->runner_up_ratio
      << "\n  occlusion_aware: " << (automatic->occlusion_aware ? "true" : "false")
      << "\n  initial_scale: " << automatic->similarity.scale << "\n  hypotheses:\n";
  for (const PoseHypothesis& hypothesis : automatic->hypotheses)
    out << "    - {start: \"" << hypothesis.start << "\", robust_residual_mm2: " << hypothesis.robust_residual
        << ", close_residual_mm2: " << hypothesis.close_residual << ", coverage: " << hypothesis.coverage << ", scale: " << hypothesis.transform.scale << "}\n";
  if (fit.symmetry) {
    const SymmetryStage& symmetry = *fit.symmetry;
    out << "  # the fit redone from landmarks made symmetric about the scan's symmetry plane (symmetry_plane.h)\n"
        << "  symmetry:\n    refit: " << (symmetry.refit ? "true" : "false") << "\n    plane_turn_deg: "
        << symmetry.plane.turn_deg << "\n    mirror_inlier_share: " << symmetry.plane.inlier_share
        << "\n    mirror_rms_mm: " << symmetry.plane.rms_mm << "\n    landmarks: " << symmetry.landmarks.size ()
        << "\n    outcome: \"" << yamlEscaped (symmetry.outcome) << "\"\n";
  }
  return out.str ();
}

void
checkDetectedLandmarksPath (const std::string& path)
{
  const std::string extension = formatExtension (path);
  if (extension == ".bnd")
    throw InvalidInputError (path + ": detected landmarks cannot be written as BU .bnd (its 83 rows need points the "
                                    "face template does not define); use .lm3 or .txt");
  if (extension != ".lm3" && extension != ".txt" && extension != ".lmk" && extension != ".xyz")
    throw InvalidInputError (path + ": detected landmarks are written as .lm3 or text (.txt, .lmk, .xyz), not '" +
                             extension + "'");
  checkOutputPath (path);
}

void
saveDetectedLandmarks (const std::string& path, const LandmarkSet& landmarks)
{
  checkDetectedLandmarksPath (path);
  if (formatExtension (path) != ".lm3") {
    saveLandmarks (path, landmarks);
    return;
  }
  const LandmarkMapping table = loadLandmarkMapping (dataFile ("launch_configs/landmarks/bosphorus.yaml"));
  LandmarkSet labelled;
  labelled.setUnit (landmarks.getUnit ());
  for (const auto& [label, name] : table.entries ())
    if (const Landmark* landmark = landmarks.find (name))
      labelled.add (label, landmark->position);
  saveLandmarks (path, labelled);
}

void
printFitSummary (std::ostream& out, const std::string& output, const FitResult& result, const FitQuality& quality)
{
  out << "mlw_fit: wrote " << output << " in " << std::fixed << std::setprecision (2) << result.report.total_seconds
      << " s; similarity scale " << std::setprecision (4) << result.similarity.scale << ", landmark RMS "
      << std::setprecision (2) << result.report.similarity_landmark_rms << " mm; distance to the scan "
      << (quality.exact_surface ? "surface" : "points") << " over all " << quality.vertices << " fitted vertices: median "
      << quality.median_mm << " mm, " << std::setprecision (1) << 100.0 * quality.below_1mm << " % under 1 mm, "
      << quality.beyond_tau << " beyond tau (" << std::setprecision (0) << quality.tau_mm << " mm); "
      << std::setprecision (1) << 100.0 * quality.face_coverage << " % of the face with a correspondence\n";
}

} // namespace mlw_app
