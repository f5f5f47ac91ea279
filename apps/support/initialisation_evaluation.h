#pragma once
// `mlw_eval init`: fitting without landmarks against fitting with them, on `mlw_synth scans` sets: error to the
// ground truth, the pose found (the head rotation error: the fitted face's upper-face landmarks laid rigidly onto the
// exact ones; beside it the similarity against the manifest's pose, and the scale) and the detected landmarks
// against the exact ones (STEM_gt.lm3, written by `mlw_synth scans --true-landmarks`).

#include <functional>
#include <string>
#include <vector>

namespace mlw_app {

struct InitialisationEvaluationArguments
{
  std::vector<std::string> sets;  ///< directories written by `mlw_synth scans` (manifest.csv, generation.yaml inside)
  std::string output;             ///< directory: init_scans.csv, init_landmarks.csv, init_summary.md
  std::string model;              ///< default: models/default.mlw.gz
  std::string config = "fit_static.yaml";  ///< under launch_configs/ unless a path
  int count = 0;                  ///< scans per set (0: all)
  unsigned threads = 0;
  /** The automatic fits search again occlusion-aware when the plain search refuses a scan (mlw_fit --occluded);
    * false (the default): the plain search alone, as mlw_fit without the flag. */
  bool occlusion_retry = false;
};

/** Fits every scan twice with MLW (the set's landmarks; none, unit not given: --unit auto) and writes the tables,
  * atomically; \a log gets one line per fit. Returns the Markdown summary. */
std::string
runInitialisationEvaluation (const InitialisationEvaluationArguments& arguments,
                             const std::function<void (const std::string&)>& log);

} // namespace mlw_app
