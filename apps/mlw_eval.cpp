// mlw_eval: evaluation tools. `mlw_eval quality` trains the multilinear wavelet model and the two baselines
// of the paper (global multilinear, local wavelet PCA) on one synthetic ICT database and writes their
// compactness, generalization and specificity as Markdown, CSV and PNG charts. `mlw_eval fit` fits the MLW model
// (one run per launch config) and both baselines to synthetic test scans and tabulates their accuracy.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/model/model_quality.h>
#include <pcl/mlwave/common/progress_bar.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>
#include <pcl/mlwave/synth/expression_recipes.h>
#include <pcl/mlwave/synth/face_generator.h>
#include <pcl/mlwave/synth/ict_face_kit.h>
#include <pcl/mlwave/synth/training_database.h>

#include "app_support.h"
#include "chart_png.h"
#include "fit_evaluation_run.h"
#include "initialisation_evaluation.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

using namespace pcl::mlwave;

namespace {

struct QualityArguments
{
  std::string ict_dir;      ///< empty: mlw_app::ictDirectory
  std::string expressions;  ///< empty: the shipped launch_configs/synth/expressions.yaml
  std::string output;
  int identities = 99;
  std::uint64_t seed = 2014;
  std::string coupling = "identity_dependent";
  std::string basis = "linear";
  std::vector<std::string> models {"mlw", "global", "lpca"};
  bool save_models = false;
  bool plots = true;
  QualityOptions options;
  std::string prior = "gaussian";
};

double
secondsSince (std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
}

QualityModel
parseModel (const std::string& name)
{
  if (name == "mlw")
    return QualityModel::MultilinearWavelet;
  if (name == "global")
    return QualityModel::GlobalMultilinear;
  if (name == "lpca")
    return QualityModel::LocalWaveletPca;
  throw InvalidInputError ("unknown model '" + name + "' (mlw, global, lpca)");
}

std::string
shortName (QualityModel model)
{
  switch (model) {
  case QualityModel::MultilinearWavelet: return "MLW";
  case QualityModel::GlobalMultilinear: return "global";
  case QualityModel::LocalWaveletPca: return "local PCA";
  }
  return "?";
}

/** Compactness curves, generalization and specificity bars; a message instead when charts cannot be rendered. */
void
writePlots (const QualityReport& report, const std::filesystem::path& output)
{
  std::string reason;
  if (!plot::chartsAvailable (reason)) {
    std::cerr << "mlw_eval: plots skipped: " << reason << "\n";
    return;
  }
  std::vector<plot::LineSeries> curves;
  for (const ModelQuality& m : report.models)
    for (const CompactnessCurve& curve : m.compactness) {
      plot::LineSeries line;
      line.name = shortName (m.model) + " " + (curve.mode == "pca" ? std::string ("components") : curve.mode);
      for (Eigen::Index k = 0; k < curve.cumulative.size (); ++k) {
        line.x.push_back (static_cast<double> (k + 1));
        line.y.push_back (curve.cumulative[k]);
      }
      curves.push_back (std::move (line));
    }
  std::vector<std::string> categories;
  plot::BarSeries shape {"each face", {}}, identity {"one identity code", {}}, box {"within the box prior", {}},
    specificity {"specificity", {}};
  const double none = std::numeric_limits<double>::quiet_NaN ();
  for (const ModelQuality& m : report.models) {
    categories.push_back (shortName (m.model));
    shape.values.push_back (m.shape.available ? m.shape.mean_mm : none);
    identity.values.push_back (m.identity.available ? m.identity.mean_mm : none);
    box.values.push_back (m.box.available ? m.box.mean_mm : none);
    specificity.values.push_back (m.specificity.available ? m.specificity.mean_mm : none);
  }
  std::string error;
  const auto check = [&] (bool ok, const std::filesystem::path& path) {
    if (ok)
      std::cout << "wrote " << path.string () << "\n";
    else
      std::cerr << "mlw_eval: " << error << "\n";
  };
  check (plot::writeLineChart ((output / "compactness.png").string (), "Compactness", "components per mode",
                               "cumulative variance fraction", curves, error),
         output / "compactness.png");
  check (plot::writeBarChart ((output / "generalization.png").string (), "Generalization (leave one identity out)",
                              "mean vertex error (mm)", categories, {shape, identity, box}, error),
         output / "generalization.png");
  check (plot::writeBarChart ((output / "specificity.png").string (), "Specificity", "distance to nearest training face (mm)",
                              categories, {specificity}, error),
         output / "specificity.png");
}

int
runQuality (QualityArguments& arguments)
{
  const auto start = std::chrono::steady_clock::now ();
  const auto log = [&] (const std::string& line) {
    std::cerr << "[" << std::fixed << std::setprecision (1) << secondsSince (start) << " s] " << line << "\n";
  };
  QualityOptions& options = arguments.options;
  options.basis = parseWaveletBasis (arguments.basis);
  options.prior = parseWeightPrior (arguments.prior);
  options.models.clear ();
  for (const std::string& name : arguments.models)
    options.models.push_back (parseModel (name));
  options.log = log;
  const std::filesystem::path output (arguments.output);
  std::filesystem::create_directories (output);
  if (arguments.save_models)
    options.model_directory = output.string ();

  // Defaults that do not depend on the working folder.
  const std::string expressions = arguments.expressions.empty ()
                                    ? mlw_app::dataFile ("launch_configs/synth/expressions.yaml")
                                    : arguments.expressions;
  const std::string ict_dir = mlw_app::ictDirectory (arguments.ict_dir);
  const ExpressionRecipes recipes = ExpressionRecipes::load (expressions);
  IctFaceKit::Options kit_options;
  kit_options.expressions = recipes.shapesUsed ();
  const auto kit = std::make_shared<const IctFaceKit> (IctFaceKit::load (ict_dir, kit_options));
  const FaceGenerator generator (kit, arguments.coupling == "additive" ? ExpressionCoupling::Additive
                                                                        : ExpressionCoupling::IdentityDependent);
  const IctTemplate ict = buildIctTemplate (ict_dir);
  log ("ICT template and generator ready");
  TrainingDatabase database =
    makeTrainingDatabase (generator, recipes, *ict.resampler, arguments.identities, arguments.seed, 0, progressBars (),
                         options.threads);
  log ("database: " + std::to_string (database.identities) + " identities x " + std::to_string (database.expressions) +
       " expressions");
  const auto face_template = std::make_shared<const FaceTemplate> (ict.face_template);
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid ();

  const QualityReport report = evaluateModelQuality (database.grid_shapes, database.identities, database.expressions,
                                                     hierarchy, face_template, options);
  std::string markdown = formatQualityMarkdown (report);
  markdown += "\nSynthetic ICT database: seed " + std::to_string (arguments.seed) + ", " + arguments.coupling +
              " expressions, " + toString (options.basis) + " wavelet.\n";
  writeFileAtomically ((output / "quality.md").string (), markdown);
  writeFileAtomically ((output / "quality.csv").string (), formatQualityCsv (report));
  writeFileAtomically ((output / "compactness.csv").string (), formatCompactnessCsv (report));
  std::cout << markdown << "\nwrote " << (output / "quality.md").string () << ", quality.csv, compactness.csv\n";
  if (arguments.plots)
    writePlots (report, output);
  return 0;
}

/** Cumulative error curves per set: whole face and detail region. */
void
writeFitPlots (const mlw_app::FitEvaluationOutcome& outcome, const std::filesystem::path& output)
{
  std::string reason;
  if (!plot::chartsAvailable (reason)) {
    std::cerr << "mlw_eval: plots skipped: " << reason << "\n";
    return;
  }
  for (const std::string& set : outcome.sets)
    for (const bool detail : {false, true}) {
      std::vector<plot::LineSeries> lines;
      for (const mlw_app::ErrorCurve& curve : outcome.curves)
        if (curve.set == set && curve.detail == detail)
          lines.push_back ({curve.method, curve.thresholds, [&] {
                              std::vector<double> percent;
                              for (double f : curve.fractions)
                                percent.push_back (100.0 * f);
                              return percent;
                            }()});
      const std::filesystem::path path = output / (set + (detail ? "_cumulative_detail.png" : "_cumulative.png"));
      std::string error;
      if (plot::writeLineChart (path.string (),
                                set + (detail ? ": characteristic detail region" : ": whole face"),
                                "error to ground truth (mm)", "vertices below (%)", lines, error))
        std::cout << "wrote " << path.string () << "\n";
      else
        std::cerr << "mlw_eval: " << error << "\n";
    }
}

int
runFit (const mlw_app::FitEvaluationArguments& arguments, const std::string& configs, bool plots)
{
  mlw_app::FitEvaluationArguments run = arguments;
  run.configs.clear ();
  std::stringstream list (configs);
  for (std::string item; std::getline (list, item, ',');)
    if (!item.empty ())
      run.configs.push_back (item);
  const auto start = std::chrono::steady_clock::now ();
  const auto log = [&] (const std::string& line) {
    std::cerr << "[" << std::fixed << std::setprecision (1) << secondsSince (start) << " s] " << line << std::endl;
  };
  const mlw_app::FitEvaluationOutcome outcome = mlw_app::runFitEvaluation (run, log);
  std::cout << outcome.markdown << "\nwrote " << (std::filesystem::path (run.output) / "fit_summary.md").string ()
            << ", fit_summary.csv, fit_scans.csv\n";
  if (plots)
    writeFitPlots (outcome, run.output);
  return 0;
}

} // namespace

int
main (int argc, char** argv)
{
  CLI::App app {"mlw_eval: pcl_mlwave evaluation tools", "mlw_eval"};
  app.require_subcommand (1);
  app.footer (mlw_app::standardFooter ());

  QualityArguments quality;
  CLI::App* quality_command = app.add_subcommand (
    "quality", "compactness, generalization and specificity of the MLW model and its two baselines on a synthetic ICT "
               "database (Markdown, CSV and PNG into --output)");
  quality_command->footer (mlw_app::standardFooter ());
  mlw_app::addIctOption (*quality_command, quality.ict_dir);
  quality_command->add_option ("--expressions", quality.expressions,
                               "expression recipes (YAML; default: " +
                                 mlw_app::dataFile ("launch_configs/synth/expressions.yaml") + ")");
  mlw_app::addOutputOption (*quality_command, quality.output, "output directory");
  quality_command->add_option ("--identities", quality.identities, "synthetic identities (x 25 expressions)")
    ->check (CLI::Range (3, 100000))
    ->capture_default_str ();
  quality_command->add_option (mlw_app::flag::kSeed.names, quality.seed, "database seed")->capture_default_str ();
  mlw_app::addCouplingOption (*quality_command, quality.coupling)->capture_default_str ();
  quality_command->add_option ("--models", quality.models, "models to evaluate (mlw, global, lpca)")
    ->check (CLI::IsMember ({"mlw", "global", "lpca"}))
    ->capture_default_str ();
  quality_command->add_option ("--basis", quality.basis, "wavelet basis (linear, cubic)")->capture_default_str ();
  QualityOptions& o = quality.options;
  quality_command->add_option ("--mlw-identity-rank", o.mlw_identity_rank, "MLW identity rank per coefficient")
    ->capture_default_str ();
  quality_command->add_option ("--mlw-expression-rank", o.mlw_expression_rank, "MLW expression rank per coefficient")
    ->capture_default_str ();
  quality_command->add_option ("--global-identity-rank", o.global.identity_rank, "global identity rank (0: by variance)")
    ->capture_default_str ();
  quality_command
    ->add_option ("--global-expression-rank", o.global.expression_rank, "global expression rank (0: by variance)")
    ->capture_default_str ();
  quality_command->add_option ("--global-variance", o.global.variance_fraction, "variance kept by automatic global ranks")
    ->check (CLI::Range (1e-6, 1.0))
    ->capture_default_str ();
  quality_command->add_option ("--held-out", o.held_out_identities, "identities left out in turn (0: no generalization)")
    ->check (mlw_app::atLeast (0))
    ->capture_default_str ();
  quality_command->add_option ("--samples", o.specificity_samples, "random faces per model (0: no specificity)")
    ->check (mlw_app::atLeast (0))
    ->capture_default_str ();
  quality_command->add_option ("--prior", quality.prior, "specificity sampling prior")
    ->check (CLI::IsMember ({"gaussian", "box"}))
    ->capture_default_str ();
  quality_command->add_option ("--box-k", o.box_k, "box half-width in training spreads")
    ->check (CLI::NonNegativeNumber)
    ->capture_default_str ();
  quality_command->add_option ("--als-iterations", o.als_iterations, "alternating least squares iterations")
    ->check (mlw_app::atLeast (1))
    ->capture_default_str ();
  mlw_app::addThreadsOption (*quality_command, o.threads)->capture_default_str ();
  quality_command->add_flag ("--save-models", quality.save_models,
                             "save the global and local PCA models into the output directory");
  quality_command->add_flag ("!--no-plots", quality.plots, "write no PNG charts");

  mlw_app::FitEvaluationArguments fit;
  fit.train_config = mlw_app::dataFile ("launch_configs/train_default.yaml");
  std::string fit_configs = "fit_static.yaml,fit_smooth.yaml";
  bool fit_plots = true;
  CLI::App* fit_command = app.add_subcommand (
    "fit", "fit the MLW model (one run per launch config), the global multilinear and the local wavelet PCA baselines "
           "to `mlw_synth scans` test sets; error to ground truth and to the data (Markdown, CSV, PNG into --out)");
  fit_command->footer (mlw_app::standardFooter ());
  fit_command->add_option ("--set", fit.sets, "test set directory (manifest.csv inside); repeatable")->required ();
  mlw_app::addOutputOption (*fit_command, fit.output, "output directory (baselines are cached here)", "--out");
  mlw_app::addModelOption (*fit_command, fit.model, "MLW model (default " + mlw_app::dataFile ("models/default.mlw.gz") + ")");
  fit_command->add_option ("--global", fit.global_model,
                           "global multilinear model (default: OUT/global_multilinear.mlwg, trained when missing)");
  fit_command->add_option ("--local-pca", fit.local_pca,
                           "local wavelet PCA (default: OUT/local_wavelet_pca.mlwl, trained when missing)");
  fit_command->add_option ("--configs", fit_configs, "MLW launch configs, comma separated (in " + mlw_app::dataFile ("launch_configs") + " unless a path)")
    ->capture_default_str ();
  fit_command->add_option ("--methods", fit.methods,
                           "only these methods (mlw_<config stem>, global, local_pca); default all");
  fit_command->add_option ("--train-config", fit.train_config, "training database of the baselines")->capture_default_str ();
  mlw_app::addIctOption (*fit_command, fit.ict_dir);
  fit_command->add_option ("--count", fit.count, "scans per set (0: all)")->check (mlw_app::atLeast (0));
  fit_command->add_option ("--hold-out-expression", fit.hold_out_expression,
                           "leave one expression out (a BU code: AN DI FE HA SA SU): train MLW and both baselines "
                           "without it and fit only the sets' scans of it");
  mlw_app::addThreadsOption (*fit_command, fit.threads);
  fit_command->add_option ("--global-normal-angle", fit.global_normal_angle_deg,
                           "normal test of the global fitter in degrees (the authors: 45; 180: off)")
    ->capture_default_str ();
  fit_command->add_option ("--local-pca-expression", fit.local_pca_expression,
                           "what the local PCA is told: label (the expression class, apex level; unseen expressions: the nearest training label), neutral (nothing: NE00) or intensity "
                           "(also the scan's true intensity, which real data lack)")
    ->check (CLI::IsMember ({"label", "intensity", "neutral"}))
    ->capture_default_str ();
  fit_command->add_flag ("!--no-vertex-files", fit.vertex_files, "write no per-vertex CSV files");
  fit_command->add_flag ("!--no-plots", fit_plots, "write no PNG charts");

  mlw_app::InitialisationEvaluationArguments init;
  CLI::App* init_command = app.add_subcommand (
    "init", "fit the MLW model to `mlw_synth scans` sets with and without landmarks: ground-truth error, the pose found "
            "(head rotation by the landmarks, similarity, scale) and the detected landmarks against the exact ones (init_*.csv, init_summary.md into --out)");
  init_command->footer (mlw_app::standardFooter ());
  init_command->add_option ("--set", init.sets, "test set directory (manifest.csv inside); repeatable")->required ();
  mlw_app::addOutputOption (*init_command, init.output, "output directory");
  mlw_app::addModelOption (*init_command, init.model, "MLW model (default " + mlw_app::dataFile ("models/default.mlw.gz") + ")");
  init_command->add_option ("--config", init.config, "launch config of both fits")->capture_default_str ();
  init_command->add_option ("--count", init.count, "scans per set (0: all)")->check (mlw_app::atLeast (0));
  init_command->add_flag ("--occluded", init.occlusion_retry,
                          "as mlw_fit --occluded: search again occlusion-aware where the plain pose search refuses a scan");
  mlw_app::addThreadsOption (*init_command, init.threads);

  if (const auto done = mlw_app::parse (app, argc, argv))
    return *done;
  return mlw_app::run ("mlw_eval", [&] {
    if (quality_command->parsed ())
      return runQuality (quality);
    if (init_command->parsed ()) {
      std::cout << mlw_app::runInitialisationEvaluation (init, [] (const std::string& line) { std::cerr << "mlw_eval init: " << line << "\n"; });
      return 0;
    }
    return runFit (fit, fit_configs, fit_plots);
  });
}
