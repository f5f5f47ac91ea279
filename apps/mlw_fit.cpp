// mlw_fit: fits the multilinear wavelet model to one scan (paper section 5) and writes the fitted mesh, the
// weights, the similarity, per-vertex distances and a report. Without --landmarks the face and its pose are found
// from the scan's geometry (automatic_initialisation.h) and the model's own landmarks are written as detected ones.
#include "app_support.h"
#include "fit_support.h"
#include "fitted_mesh.h"
#include "output_set.h"

#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/scan_fit.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/io/fit_result_io.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/common/launch_config.h>

#include <csignal>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>

using namespace pcl::mlwave;

int
main (int argc, char** argv)
{
  CLI::App app {"mlw_fit: fit the multilinear wavelet face model to a scan", "mlw_fit"};
  app.footer (std::string ("Outputs beside MESH (BASE = MESH without its extension): BASE.weights.txt, "
                           "BASE.transform.txt, BASE.distances.csv, BASE.landmarks.txt, BASE.report.yaml; written as one set, the mesh "
                           "last (a mesh on disk means the files beside it are of its fit). A .ply mesh carries per "
                           "vertex mask (1: filled, no data), confidence (0..1) and scan_distance_mm.\n"
                           "Without --landmarks the pose is found automatically (report section 'pose'); BASE.landmarks.txt "
                           "then holds the detected landmarks (--landmarks-out writes them as .lm3 too). A scan that holds "
                           "no face exits with code 5.\n") +
              mlw_app::standardFooter ());
  mlw_app::ScanFlags scan_flags;
  mlw_app::addScanFlags (app, scan_flags);
  std::string output, model_path = mlw_app::dataFile ("models/default.mlw.gz"), config_path, frame = "scan";
  mlw_app::FitFlags fit_flags;
  bool quiet = false;
  bool occluded = false;
  std::string landmarks_out;
  int stop_after_files = 0;  // testing: SIGKILL after this many output files were moved into place
  mlw_app::addOutputOption (app, output,
                            "fitted mesh: " + mlw_app::writableMeshExtensionList () +
                              "; eye and mouth openings kept, other masked grid vertices filled (--holes)");
  mlw_app::FittedMeshOptions mesh_options;
  mlw_app::addFittedMeshFlags (app, mesh_options);
  mlw_app::addModelOption (app, model_path)->capture_default_str ();
  mlw_app::addConfigOption (app, config_path,
                            "launch config (default " + mlw_app::dataFile ("launch_configs/fit_static.yaml") +
                              "; fit_smooth.yaml beside it smooths with rho_S = 100)");
  app.add_option ("--frame", frame, "coordinates of the output mesh: scan (default) or model")
    ->check (CLI::IsMember ({"scan", "model"}));
  mlw_app::addFitFlags (app, fit_flags);
  app.add_option ("--landmarks-out", landmarks_out,
                  "also write the landmarks of the fitted face here: Bosphorus .lm3 or text (.txt); BU .bnd is refused");
  app.add_flag ("--occluded", occluded,
                "without --landmarks: the scan may hold an occluder (a hand); when the pose search refuses it, search "
                "again letting the face hide behind what lies more than 10 mm in front of it");
  mlw_app::addQuietFlag (app, quiet);
  app.add_option ("--stop-after-files", stop_after_files, "testing: die by SIGKILL after N outputs are in place")
    ->group ("");
  if (const auto done = mlw_app::parse (app, argc, argv))
    return *done;

  return mlw_app::run ("mlw_fit", [&] () -> int {
    // Every output is checked before the fit, so that a bad path fails at once and not after it.
    mlw_app::checkFitOutputs (output);
    mlw_app::checkFittedMeshOutput (output, mesh_options);
    if (!landmarks_out.empty ())
      mlw_app::checkDetectedLandmarksPath (landmarks_out);
    const auto model = std::make_shared<const MultilinearWaveletModel> (loadModel (model_path));
    const std::string config_file = config_path.empty () ? mlw_app::dataFile ("launch_configs/fit_static.yaml") : config_path;
    const LaunchConfig config = LaunchConfig::load (config_file);
    const FittingOptions options = mlw_app::applyFitFlags (loadFittingOptions (config), fit_flags);
    AutomaticInitialisationOptions search = loadAutomaticInitialisationOptions (config);
    search.occlusion_retry = search.occlusion_retry || occluded;
    MultilinearWaveletFitter fitter (model);
    fitter.setOptions (options);

    mlw_app::ScanInput input = mlw_app::loadScanInput (scan_flags, *model);
    for (const std::string& warning : input.warnings)
      std::cerr << "mlw_fit: warning: " << warning << "\n";
    const FittingTarget target = FittingTarget::fromMesh (input.scan);
    if (!quiet)
      std::cout << "mlw_fit: " << scan_flags.scan << ": " << target.size () << " points, " << input.landmarks.size ()
                << " landmarks; " << toString (options.solver) << " solver, rho_S = " << options.smoothing_weight << "\n";
    // Without landmarks: the pose of the mean face found on the scan, a surface-only fit from it, then the fit redone
    // from landmarks made symmetric about the scan's mirror plane (fitScan's symmetry stage).
    const bool automatic = scan_flags.landmarks.empty ();
    ScanFit fit;
    try {
      fit = fitScan (fitter, target, automatic ? std::nullopt : std::optional<LandmarkSet> (input.landmarks), search);
    }
    catch (const NoFaceError& error) {
      std::cerr << "mlw_fit: error: " << scan_flags.scan << ": " << error.what () << "\n";
      return mlw_app::kNoFaceExitCode;
    }
    const std::optional<AutomaticInitialisation>& found = fit.initialisation;
    if (found && !quiet)
      std::cout << "mlw_fit: pose found without landmarks (" << found->method << "): " << std::fixed
                << std::setprecision (1) << 100.0 * found->coverage << " % of the mean face within 3 mm, scale "
                << std::setprecision (3) << found->similarity.scale << "\n";
    if (fit.symmetry && !quiet)
      std::cout << "mlw_fit: symmetry stage: " << fit.symmetry->outcome << "\n";
    const FitResult& result = fit.result;
    const LandmarkSet& data_landmarks = fit.reported_landmarks;  // without landmarks every template landmark
    for (const std::string& warning : result.report.warnings)
      std::cerr << "mlw_fit: warning: " << warning << "\n";

    int moved = 0;
    const FitQuality quality = mlw_app::saveFitOutputs (
      output, fitter, result, data_landmarks, frame == "model", scan_flags, model_path, config_file, options,
      input.scan, mesh_options, [&] (const std::string&) {
        if (stop_after_files > 0 && ++moved >= stop_after_files)
          std::raise (SIGKILL);  // testing an interrupted write: dies as a killed process would
      }, mlw_app::poseReportYaml (fit));
    if (!landmarks_out.empty ())
      mlw_app::saveDetectedLandmarks (landmarks_out, fitter.modelLandmarks (result.fitted_vertices, data_landmarks));
    for (const std::string& warning : quality.warnings)
      std::cerr << "mlw_fit: warning: " << warning << "\n";
    if (!quiet)
      mlw_app::printFitSummary (std::cout, output, result, quality);
    return mlw_app::kOk;
  });
}
