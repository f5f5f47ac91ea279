#pragma once
// `mlw_eval fit`: the four fitting methods of the paper's sections 6.2/6.3 (MLW with each launch config, the
// global multilinear and the local wavelet PCA baselines) on synthetic Bosphorus-layout test sets, with
// per-vertex errors to the ground truth and to the data. Charts are drawn by mlw_eval (VTK stays there).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mlw_app {

struct FitEvaluationArguments
{
  std::vector<std::string> sets;  ///< directories written by `mlw_synth scans` (manifest.csv inside)
  std::string output;
  std::string model;              ///< default: models/default.mlw.gz
  std::string global_model;       ///< empty: OUT/global_multilinear.mlwg, trained when missing
  std::string local_pca;          ///< empty: OUT/local_wavelet_pca.mlwl, trained when missing
  std::vector<std::string> configs {"fit_static.yaml", "fit_smooth.yaml"};  ///< under launch_configs/ unless a path
  std::string train_config = "train_default.yaml";  ///< the baselines' training database, under launch_configs/ unless a path
  std::string ict_dir;
  std::vector<std::string> methods;  ///< empty: all (mlw configs, global, local_pca)
  /** What the local PCA is told of a scan's expression: "label" (the expression class only, at its apex
    * training level, as a Bosphorus file name tells it) or "intensity" (the class at the training level
    * nearest the scan's true intensity: ground truth that real data do not carry). */
  std::string local_pca_expression = "label";  ///< or "intensity", or "neutral" (NE00 for every scan: no label)
  int count = 0;                  ///< scans per set (0: all)
  /** Leave-one-expression-out: when a BU code (e.g. "SU"), the MLW model and both baselines are trained anew on
    * the training database without that expression's four levels, and only the sets' scans of that expression are
    * fitted, so every method meets an expression its training never held. */
  std::string hold_out_expression;
  unsigned threads = 0;
  bool vertex_files = true;       ///< per-vertex CSV per scan and method
  /** Global fitter: the authors' normal test (FACTS.md section 1: 45 degrees). */
  double global_normal_angle_deg = 45.0;
};

/** One cumulative error curve of one method on one set. */
struct ErrorCurve
{
  std::string set;
  std::string method;
  bool detail = false;  ///< characteristic detail region only
  std::vector<double> thresholds;
  std::vector<double> fractions;
};

struct FitEvaluationOutcome
{
  std::vector<std::string> sets;  ///< set names in order
  std::vector<ErrorCurve> curves;
  std::string markdown;
};

/** Runs the evaluation and writes OUT/fit_scans.csv, OUT/fit_summary.csv, OUT/fit_summary.md and (with
  * vertex_files) OUT/vertices/SET/SCAN.METHOD.csv, all atomically; \a log gets progress lines. */
FitEvaluationOutcome
runFitEvaluation (const FitEvaluationArguments& arguments, const std::function<void (const std::string&)>& log);

/** The BU-3DFE training label nearest to a scan's expression code and apex fraction: NE00 for the neutral
  * (or a fraction under 1/8), otherwise CODE0k with k = round (4 * fraction) clamped to 1..4 (level k is
  * k / 4 of the apex). */
std::string
nearestTrainingLabel (const std::string& code, double fraction);

/** The training label of an expression class alone: NE00, or the apex level CODE04. */
std::string
apexTrainingLabel (const std::string& code);

} // namespace mlw_app
