#pragma once
// What mlw_fit, mlw_track and mlw_eval share: scan + landmark loading (mapping tables, units), fitting
// flags on top of a launch config, and the fit's side outputs.

#include "fitted_mesh.h"

#include <pcl/mlwave/fitting/fit_quality.h>
#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_options.h>
#include <pcl/mlwave/fitting/scan_fit.h>
#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/common/mesh.h>

#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {
class MultilinearWaveletModel;
class MultilinearWaveletFitter;
struct AutomaticInitialisation;
}
} // namespace pcl

namespace mlw_app {

/** The scan and its landmarks as given on the command line. */
struct ScanFlags
{
  std::string scan;
  std::string landmarks;
  /** A mapping table, "none" (names are template names), or empty: chosen by the landmark format. */
  std::string landmark_mapping;
  /** mm, cm, m, or auto (mm unless the landmark spread says otherwise). */
  std::string unit = "mm";
};

void
addScanFlags (CLI::App& app, ScanFlags& flags);

/** The mapping table for a landmark file: Bosphorus .lm3 and BU .bnd have one shipped; other formats are
  * read as template names. */
std::string
defaultLandmarkMapping (const std::string& landmark_path);

/** A scan in mm with its landmarks under template names. */
struct ScanInput
{
  pcl::mlwave::Mesh scan;
  pcl::mlwave::LandmarkSet landmarks;
  std::vector<std::string> warnings;
};

/** A scan with fewer points cannot constrain a face (a corrupt or mistaken file): refused, not fitted. */
constexpr long kMinimumScanPoints = 100;

/** Loads the scan and landmarks, maps landmark names, checks the unit against the landmarks of \a model's mean
  * face. Without landmarks (flags.landmarks empty) the unit is checked against the scan's spread instead
  * (estimateScanUnit) and the landmark set is left empty. Throws InvalidInputError for a scan of fewer than kMinimumScanPoints points or no usable landmark (naming
  * the files); misspelled landmark labels are dropped with a warning. */
ScanInput
loadScanInput (const ScanFlags& flags, const pcl::mlwave::MultilinearWaveletModel& model);

/** \a landmarks under template names through \a mapping (as ScanFlags::landmark_mapping). A label the table does not
  * know at all (neither mapped nor listed unmapped: a misspelling) is dropped with a line in \a warnings naming it
  * and \a landmark_path. */
pcl::mlwave::LandmarkSet
mapLandmarks (const pcl::mlwave::LandmarkSet& landmarks, const std::string& landmark_path, const std::string& mapping,
              std::vector<std::string>* warnings = nullptr);

/** Command-line overrides of the launch config's fit section. */
struct FitFlags
{
  std::string solver;
  std::optional<double> smoothing_weight;
  std::optional<double> max_distance;
  std::optional<unsigned> threads;
};

void
addFitFlags (CLI::App& app, FitFlags& flags);

pcl::mlwave::FittingOptions
applyFitFlags (pcl::mlwave::FittingOptions options, const FitFlags& flags);

/** \a path without its extension (and a trailing ".gz"). */
std::string
outputBase (const std::string& path);

/** CSV "vertex,row,col,distance_mm,correspondence" for every grid vertex: the exact distance to the scan surface
  * (FitQuality::vertex_distances; empty where masked) and whether the final surface term used the vertex. */
void
saveVertexDistances (const std::string& path, const pcl::mlwave::FitResult& result,
                     const pcl::mlwave::FitQuality& quality, int grid_columns);

/** The fit report as YAML: inputs, options, similarity, distance statistics, per-pass convergence, timing. */
/** \a pose_yaml (YAML lines, e.g. poseReportYaml) is appended as it is. */
void
saveFitReport (const std::string& path, const ScanFlags& scan, const std::string& model, const std::string& config,
               const pcl::mlwave::FittingOptions& options, const pcl::mlwave::FitResult& result,
               const pcl::mlwave::FitQuality& quality, const std::string& pose_yaml = {});

/** The report's `pose:` section: how the pose was found ("landmarks", or the automatic initialisation's method,
  * coverage, residuals and refined hypotheses, and the symmetry stage), so that a user can judge a landmark-free fit. */
std::string
poseReportYaml (const pcl::mlwave::ScanFit& fit);

/** mlw_fit's exit code for a scan fitted without landmarks that holds no face (NoFaceError). */
constexpr int kNoFaceExitCode = 5;

/** Checks that detected landmarks can be written to \a path: a Bosphorus .lm3 or a text file (.txt, .lmk, .xyz);
  * a BU .bnd is refused (its 83-row layout needs points the template does not define). Throws InvalidInputError. */
void
checkDetectedLandmarksPath (const std::string& path);

/** Writes \a landmarks (template names) to \a path: .lm3 under the Bosphorus labels of
  * launch_configs/landmarks/bosphorus.yaml (landmarks it does not map are left out), text files under template
  * names. Atomic. */
void
saveDetectedLandmarks (const std::string& path, const pcl::mlwave::LandmarkSet& landmarks);

/** The outputs of one fit, as mlw_fit writes them: the sidecars BASE.weights.txt, BASE.transform.txt,
  * BASE.distances.csv, BASE.landmarks.txt, BASE.report.yaml (BASE = \a output without its extension), then the
  * mesh \a output last. */
std::vector<std::string>
fitOutputPaths (const std::string& output);

/** Checks, before a fit, that every one of fitOutputPaths (\a output) can be written and that \a output is a mesh
  * format saveMesh writes (output_set.h); throws InvalidInputError naming the path otherwise. */
void
checkFitOutputs (const std::string& output);

/** Every output of one fit (fitOutputPaths), written as one set (output_set.h): staged in a hidden folder beside
  * them and moved into place with the mesh \a output last, so that a mesh on disk means that the files beside it
  * are of its fit. The mesh in the scan frame, or the model frame when \a model_frame. Distances are the FitQuality
  * of the fit against \a scan_mesh (scan frame, mm), which is returned. \a moved (testing) is called after each
  * file is moved into place, with its final path. */
pcl::mlwave::FitQuality
saveFitOutputs (const std::string& output, const pcl::mlwave::MultilinearWaveletFitter& fitter,
                const pcl::mlwave::FitResult& result, const pcl::mlwave::LandmarkSet& data_landmarks, bool model_frame,
                const ScanFlags& scan, const std::string& model_path, const std::string& config_path,
                const pcl::mlwave::FittingOptions& options, const pcl::mlwave::Mesh& scan_mesh,
                const std::function<void (const std::string&)>& moved = {}, const std::string& pose_yaml = {});

/** saveFitOutputs with the mesh written by saveFittedMesh (fitted_mesh.h) under \a mesh_options; the overload above
  * uses the default options (openings kept, no colours). */
pcl::mlwave::FitQuality
saveFitOutputs (const std::string& output, const pcl::mlwave::MultilinearWaveletFitter& fitter,
                const pcl::mlwave::FitResult& result, const pcl::mlwave::LandmarkSet& data_landmarks, bool model_frame,
                const ScanFlags& scan, const std::string& model_path, const std::string& config_path,
                const pcl::mlwave::FittingOptions& options, const pcl::mlwave::Mesh& scan_mesh,
                const FittedMeshOptions& mesh_options, const std::function<void (const std::string&)>& moved = {},
                const std::string& pose_yaml = {});

/** One line: time, similarity, landmark RMS and the FitQuality distances (exact, every fitted vertex). */
void
printFitSummary (std::ostream& out, const std::string& output, const pcl::mlwave::FitResult& result,
                 const pcl::mlwave::FitQuality& quality);

} // namespace mlw_app
