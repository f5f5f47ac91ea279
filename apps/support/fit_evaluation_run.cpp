#include "fit_evaluation_run.h"
#include "app_support.h"
#include "fit_support.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/fit_evaluation.h>
#include <pcl/mlwave/fitting/global_multilinear_fitter.h>
#include <pcl/mlwave/fitting/local_pca_adapter.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/io/csv.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/global_multilinear_model_io.h>
#include <pcl/mlwave/io/local_wavelet_pca_io.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/common/launch_config.h>
#include <pcl/mlwave/model/multilinear_wavelet_trainer.h>
#include <pcl/mlwave/template/occlusion.h>
#include <pcl/mlwave/synth/expression_recipes.h>
#include <pcl/mlwave/synth/face_generator.h>
#include <pcl/mlwave/synth/ict_face_kit.h>
#include <pcl/mlwave/synth/training_database.h>
#include <pcl/mlwave/synth/unseen_expressions.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>

using namespace pcl::mlwave;
namespace fs = std::filesystem;

namespace mlw_app {

namespace {

using Clock = std::chrono::steady_clock;

double
secondsSince (Clock::time_point start)
{
  return std::chrono::duration<double> (Clock::now () - start).count ();
}

/** One row of a scan set's manifest.csv. */
struct ScanEntry
{
  std::string scan, landmarks, ground_truth, expression, occlusion;
  std::string nearest_label;  ///< the training label nearest to the scan's expression (unseen sets), or empty
  double fraction = 0.0;
  double scale = 1.0;         ///< the true similarity scale of the scan's pose
};

std::vector<ScanEntry>
loadScanManifest (const fs::path& set)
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
                    expression = column ("expression"), fraction = column ("fraction"), occlusion = column ("occlusion");
  const auto nearest_column = std::find (header.begin (), header.end (), "nearest_label");
  const std::size_t nearest = static_cast<std::size_t> (nearest_column - header.begin ());
  const std::size_t scale = column ("scale");
  std::vector<ScanEntry> entries;
  int number = 1;
  while (std::getline (in, line)) {
    ++number;
    if (line.empty ())
      continue;
    const std::vector<std::string> fields = splitCsvRow (line, path, static_cast<std::size_t> (number));
    if (fields.size () < header.size ())
      throw FileError::atLine (path, number, "expected " + std::to_string (header.size ()) + " fields");
    ScanEntry entry;
    entry.scan = (set / fields[scan]).string ();
    entry.landmarks = (set / fields[landmarks]).string ();
    entry.ground_truth = (set / fields[truth]).string ();
    entry.expression = fields[expression];
    entry.occlusion = fields[occlusion];
    if (nearest < header.size ())
      entry.nearest_label = fields[nearest];
    try {
      entry.scale = std::stod (fields[scale]);
    }
    catch (const std::exception&) {
      throw FileError::atLine (path, number, "bad scale '" + fields[scale] + "'");
    }
    try {
      entry.fraction = std::stod (fields[fraction]);
    }
    catch (const std::exception&) {
      throw FileError::atLine (path, number, "bad fraction '" + fields[fraction] + "'");
    }
    entries.push_back (std::move (entry));
  }
  return entries;
}

/** A launch config by path, or by name under the shipped launch_configs/ ("fit_static.yaml", also written
  * "launch_configs/fit_static.yaml"), from whatever folder the tool runs in. */
std::string
configPath (const std::string& name)
{
  if (fs::exists (name))
    return name;
  const std::string prefix = "launch_configs/";
  const std::string relative = name.compare (0, prefix.size (), prefix) == 0 ? name.substr (prefix.size ()) : name;
  return dataFile (prefix + relative);
}

std::string
percent (double fraction)
{
  if (std::isnan (fraction))
    return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision (1) << 100.0 * fraction;
  return out.str ();
}

std::string
millimetres (double value)
{
  if (std::isnan (value))
    return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision (3) << value;
  return out.str ();
}

/** The training database of the default model (train_default.yaml), for the baselines. */
TrainingDatabase
baselineDatabase (const FitEvaluationArguments& arguments, const std::function<void (const std::string&)>& log)
{
  const LaunchConfig config = LaunchConfig::load (configPath (arguments.train_config));
  const int identities = static_cast<int> (config.getInteger ("identities").value_or (100));
  const auto seed = static_cast<std::uint64_t> (config.getInteger ("seed").value_or (1));
  const std::string coupling = config.getString ("coupling").value_or ("transfer");
  const std::string ict = ictDirectory (arguments.ict_dir);
  const ExpressionRecipes recipes = ExpressionRecipes::load (dataFile ("launch_configs/synth/expressions.yaml"));
  const auto kit = std::make_shared<const IctFaceKit> (IctFaceKit::load (ict));
  const FaceGenerator generator (kit, coupling == "additive" ? ExpressionCoupling::Additive
                                                             : ExpressionCoupling::IdentityDependent);
  const IctTemplate ict_template = buildIctTemplate (ict);
  log ("generating the baselines' training database: " + std::to_string (identities) + " identities, seed " +
       std::to_string (seed) + ", " + coupling + " expressions");
  return makeTrainingDatabase (generator, recipes, *ict_template.resampler, identities, seed, 0, {},
                               arguments.threads);
}

/** The database without the shapes of one expression code (its BU-3DFE levels CODE01..CODE04). */
TrainingDatabase
withoutExpression (const TrainingDatabase& all, const std::string& code)
{
  std::vector<int> kept;
  for (int e = 0; e < all.expressions; ++e)
    if (all.expression_labels[static_cast<std::size_t> (e)].rfind (code, 0) != 0)
      kept.push_back (e);
  if (static_cast<int> (kept.size ()) == all.expressions)
    throw InvalidInputError ("mlw_eval fit: --hold-out-expression " + code + ": the training database has no such expression");
  TrainingDatabase reduced;
  reduced.identities = all.identities;
  reduced.expressions = static_cast<int> (kept.size ());
  reduced.identity_coefficients = all.identity_coefficients;
  reduced.grid_shapes.resize (all.grid_shapes.rows (), 3 * reduced.identities * reduced.expressions);
  for (int i = 0; i < all.identities; ++i)
    for (std::size_t k = 0; k < kept.size (); ++k)
      reduced.grid_shapes.middleCols (3 * (i * reduced.expressions + static_cast<int> (k)), 3) =
        all.grid_shapes.middleCols (3 * (i * all.expressions + kept[k]), 3);
  for (int e : kept)
    reduced.expression_labels.push_back (all.expression_labels[static_cast<std::size_t> (e)]);
  return reduced;
}

/** A method's results over one set: pooled errors and per-scan times. */
struct Pool
{
  std::vector<double> truth, truth_detail, truth_all, truth_with_data, data;
  std::vector<double> seconds;
  std::vector<double> scale_errors;  ///< |fitted scale / true scale - 1| per scan
  int scans = 0;
  int failures = 0;
};

struct Method
{
  std::string name;   ///< file-name safe
  std::string title;  ///< for tables and charts
  std::string config;
};

} // namespace

std::string
nearestTrainingLabel (const std::string& code, double fraction)
{
  const int level = std::clamp (static_cast<int> (std::lround (4.0 * fraction)), 0, 4);
  if (code == "NE" || level == 0)
    return "NE00";
  return code + "0" + std::to_string (level);
}

std::string
apexTrainingLabel (const std::string& code)
{
  return code == "NE" ? "NE00" : code + "04";
}

FitEvaluationOutcome
runFitEvaluation (const FitEvaluationArguments& arguments, const std::function<void (const std::string&)>& log)
{
  if (arguments.sets.empty ())
    throw InvalidInputError ("mlw_eval fit: give at least one --set");
  // Every set is read before anything is trained or fitted, so that a wrong --set fails at once.
  std::vector<std::vector<ScanEntry>> set_entries;
  for (const std::string& set_dir : arguments.sets) {
    if (!fs::is_directory (set_dir))
      throw FileError (set_dir, "no such test set folder (--set takes a folder written by `mlw_synth scans`)");
    set_entries.push_back (loadScanManifest (set_dir));
  }
  const fs::path output (arguments.output);
  fs::create_directories (output);

  const std::string model_path = arguments.model.empty () ? dataFile ("models/default.mlw.gz") : arguments.model;
  auto model = std::make_shared<const MultilinearWaveletModel> (loadModel (model_path));
  log ("model " + model_path + ": " + std::to_string (model->numCoefficients ()) + " coefficients");
  const bool hold_out = !arguments.hold_out_expression.empty ();
  std::unique_ptr<TrainingDatabase> held_out_database;
  if (hold_out) {
    // Leave one expression out: every model is trained anew without it (and the baselines are not cached).
    held_out_database = std::make_unique<TrainingDatabase> (
      withoutExpression (baselineDatabase (arguments, log), arguments.hold_out_expression));
    MultilinearWaveletTrainer::Options options;
    options.identity_rank = model->identityRank ();
    options.expression_rank = model->expressionRank ();
    options.basis = model->getBasis ();
    options.threads = arguments.threads;
    const auto t = Clock::now ();
    model = std::make_shared<const MultilinearWaveletModel> (
      MultilinearWaveletTrainer (model->getHierarchyPtr (), model->getFaceTemplatePtr ())
        .train (held_out_database->grid_shapes, held_out_database->identities, held_out_database->expressions, options));
    log ("trained the MLW model without " + arguments.hold_out_expression + " (" +
         std::to_string (held_out_database->expressions) + " expressions) in " + millimetres (secondsSince (t)) + " s");
  }
  const FaceTemplate& face = model->getFaceTemplate ();

  std::vector<Method> methods;
  for (const std::string& config : arguments.configs) {
    const fs::path stem = fs::path (config).stem ();
    methods.push_back ({"mlw_" + stem.string (), "", configPath (config)});
  }
  methods.push_back ({"global", "global multilinear", ""});
  methods.push_back ({"local_pca", "local wavelet PCA (given expression)", ""});
  if (!arguments.methods.empty ())
    methods.erase (std::remove_if (methods.begin (), methods.end (),
                                   [&] (const Method& m) {
                                     return std::find (arguments.methods.begin (), arguments.methods.end (), m.name) ==
                                            arguments.methods.end ();
                                   }),
                   methods.end ());
  if (methods.empty ())
    throw InvalidInputError ("mlw_eval fit: --methods selects none of the methods");

  // The MLW fitters, one per launch config.
  std::map<std::string, std::unique_ptr<MultilinearWaveletFitter>> mlw;
  FittingOptions base_options;
  bool have_base = false;
  for (Method& method : methods) {
    if (method.config.empty ())
      continue;
    FittingOptions options = loadFittingOptions (LaunchConfig::load (method.config));
    if (arguments.threads)
      options.threads = arguments.threads;
    std::ostringstream title;
    title << "MLW " << fs::path (method.config).stem ().string () << " (rho_S = " << options.smoothing_weight << ")";
    method.title = title.str ();
    auto fitter = std::make_unique<MultilinearWaveletFitter> (model);
    fitter->setOptions (options);
    mlw[method.name] = std::move (fitter);
    if (!have_base) {
      base_options = options;
      have_base = true;
    }
  }
  if (!have_base) {
    base_options = loadFittingOptions (LaunchConfig::load (configPath ("fit_static.yaml")));
    if (arguments.threads)
      base_options.threads = arguments.threads;
  }
  const auto wants = [&] (const std::string& name) {
    return std::any_of (methods.begin (), methods.end (), [&] (const Method& m) { return m.name == name; });
  };

  // The baselines: given, cached under OUT, or trained on the default model's database.
  std::unique_ptr<TrainingDatabase> database = std::move (held_out_database);
  const auto trainingData = [&] () -> const TrainingDatabase& {
    if (!database)
      database = std::make_unique<TrainingDatabase> (baselineDatabase (arguments, log));
    return *database;
  };
  const std::string cache_suffix = hold_out ? "_without_" + arguments.hold_out_expression : "";
  GlobalMultilinearModel::ConstPtr global;
  if (wants ("global")) {
    const std::string path =
      arguments.global_model.empty () || hold_out ? (output / ("global_multilinear" + cache_suffix + ".mlwg")).string ()
                                                  : arguments.global_model;
    if ((arguments.global_model.empty () || hold_out) && !fs::exists (path)) {
      const TrainingDatabase& data = trainingData ();
      const auto t = Clock::now ();
      GlobalMultilinearModel trained =
        GlobalMultilinearModel::train (model->getFaceTemplatePtr (), data.grid_shapes, data.identities, data.expressions);
      log ("trained the global multilinear model (m2 = " + std::to_string (trained.identityRank ()) + ", m3 = " +
           std::to_string (trained.expressionRank ()) + ") in " + millimetres (secondsSince (t)) + " s");
      saveGlobalMultilinearModel (path, trained);
    }
    global = std::make_shared<const GlobalMultilinearModel> (loadGlobalMultilinearModel (path));
    log ("global model " + path);
  }
  LocalWaveletPca::ConstPtr local;
  if (wants ("local_pca")) {
    const std::string path =
      arguments.local_pca.empty () || hold_out ? (output / ("local_wavelet_pca" + cache_suffix + ".mlwl")).string ()
                                               : arguments.local_pca;
    if ((arguments.local_pca.empty () || hold_out) && !fs::exists (path)) {
      const TrainingDatabase& data = trainingData ();
      const auto t = Clock::now ();
      LocalWaveletPcaTrainer::Options options;
      options.basis = model->getBasis ();
      options.threads = arguments.threads;
      const LocalWaveletPca trained = LocalWaveletPcaTrainer (model->getHierarchyPtr (), model->getFaceTemplatePtr ())
                                        .train (data.grid_shapes, data.identities, data.expressions, options,
                                                data.expression_labels);
      log ("trained the local wavelet PCA in " + millimetres (secondsSince (t)) + " s");
      saveLocalWaveletPca (path, trained);
    }
    local = std::make_shared<const LocalWaveletPca> (loadLocalWaveletPca (path));
    log ("local wavelet PCA " + path);
  }
  database.reset ();
  std::unique_ptr<GlobalMultilinearFitter> global_fitter;
  if (global) {
    global_fitter = std::make_unique<GlobalMultilinearFitter> (global);
    FittingOptions options = base_options;
    options.max_normal_angle_deg = arguments.global_normal_angle_deg;
    global_fitter->setOptions (options);
  }
  // Local PCA: one adapted model and fitter per expression label, built when a scan first needs it.
  std::map<int, std::unique_ptr<MultilinearWaveletFitter>> local_fitters;
  const auto localFitter = [&] (int expression) -> const MultilinearWaveletFitter& {
    auto& slot = local_fitters[expression];
    if (!slot) {
      slot = std::make_unique<MultilinearWaveletFitter> (
        std::make_shared<const MultilinearWaveletModel> (localPcaAsMultilinearWavelet (*local, expression)));
      slot->setOptions (base_options);
    }
    return *slot;
  };
  // A fitter for loading scans (landmark mapping and the unit check need one).

  const std::vector<double> thresholds = [] {
    std::vector<double> x;
    for (int k = 0; k <= 100; ++k)
      x.push_back (0.05 * k);
    return x;
  }();
  FitEvaluationOutcome outcome;
  std::ostringstream scans_csv, summary_csv, markdown;
  scans_csv << std::setprecision (9);
  summary_csv << std::setprecision (9);
  scans_csv << "set,scan,expression,fraction,occlusion,method,model_expression,seconds,truth_vertices,truth_median_mm,"
               "truth_below_1mm,truth_detail_below_1mm,truth_all_vertices,truth_all_median_mm,truth_all_below_1mm,"
               "data_median_mm,data_below_1mm,fitted_scale,true_scale,truth_with_data_vertices,truth_with_data_below_1mm,"
               "error\n";
  summary_csv << "set,method,scans,failures,truth_vertices,truth_median_mm,truth_mean_mm,truth_below_1mm,"
                 "truth_detail_below_1mm,truth_all_below_1mm,data_median_mm,data_below_1mm,median_seconds,truth_all_median_mm,"
                 "median_scale_error,truth_with_data_vertices,truth_with_data_median_mm,truth_with_data_below_1mm\n";
  markdown << "# Fitting accuracy (paper sections 6.2 and 6.3)\n\n"
           << "Paper (Bosphorus, all vertices with a correspondence): 72.4 % (MLW, rho_S = 0) / 71.6 % (MLW, rho_S = 100) "
              "of the vertices under 1 mm, local wavelet PCA 63.2 %, global multilinear 62.0 %.\n\n"
           << "Error to ground truth: exact point-to-triangle distance from each fitted vertex to the ground-truth "
              "surface, over unmasked vertices with a correspondence in the final surface term (\"all\": every "
              "unmasked vertex; \"with data\": every unmasked vertex whose closest point on the true surface has the "
              "scan within 2 mm, a set fixed by the scan and the truth, the same for every method, where the first "
              "column's set is each fit's own); occluded scans only over the unoccluded region of their occlusion type. "
              "Distance to data: to the scan's triangulated surface, same vertices. Percentages and medians pool the "
              "vertices of all scans of a set.\n\n";

  for (std::size_t set_index = 0; set_index < arguments.sets.size (); ++set_index) {
    const std::string& set_dir = arguments.sets[set_index];
    const fs::path set (set_dir);
    const std::string set_name = fs::path (set_dir).filename ().empty () ? set.parent_path ().filename ().string ()
                                                                       : set.filename ().string ();
    outcome.sets.push_back (set_name);
    std::vector<ScanEntry> entries = std::move (set_entries[set_index]);
    if (hold_out)
      entries.erase (std::remove_if (entries.begin (), entries.end (),
                                     [&] (const ScanEntry& entry) { return entry.expression != arguments.hold_out_expression; }),
                     entries.end ());
    if (arguments.count > 0 && static_cast<int> (entries.size ()) > arguments.count)
      entries.resize (static_cast<std::size_t> (arguments.count));
    std::map<std::string, Pool> pools;
    for (std::size_t s = 0; s < entries.size (); ++s) {
      const ScanEntry& entry = entries[s];
      ScanFlags flags;
      flags.scan = entry.scan;
      flags.landmarks = entry.landmarks;
      const ScanInput input = loadScanInput (flags, *model);
      const FittingTarget target = FittingTarget::fromMesh (input.scan);
      const TriangleMeshSearch scan_search (input.scan);
      const TriangleMeshSearch truth_search (loadMesh (entry.ground_truth));
      std::vector<std::uint8_t> region;
      if (!entry.occlusion.empty () && entry.occlusion != "none")
        region = face.regionMask (FaceTemplate::unoccludedRegionName (parseOcclusion (entry.occlusion)));
      const std::string scan_name = fs::path (entry.scan).stem ().string ();
      for (const Method& method : methods) {
        std::string model_expression;
        Pool& pool = pools[method.name];
        ++pool.scans;
        scans_csv << set_name << ',' << scan_name << ',' << entry.expression << ',' << entry.fraction << ','
                  << entry.occlusion << ',' << method.name << ',';
        try {
          const auto t = Clock::now ();
          FitResult result;
          if (method.name == "global")
            result = global_fitter->fit (target, input.landmarks);
          else if (method.name == "local_pca") {
            // An unseen expression has no label of its own: the baseline is told the nearest training label.
            model_expression = arguments.local_pca_expression == "neutral"       ? std::string ("NE00")
                               : UnseenExpressions::isKind (entry.expression) ? entry.nearest_label
                               : arguments.local_pca_expression == "intensity"
                                 ? nearestTrainingLabel (entry.expression, entry.fraction)
                                 : apexTrainingLabel (entry.expression);
            // A held-out expression is not in the local model: it is given the neutral, the one label that
            // says nothing about the expression.
            if (hold_out && model_expression.rfind (arguments.hold_out_expression, 0) == 0)
              model_expression = "NE00";
            result = localFitter (local->expressionIndex (model_expression)).fit (target, input.landmarks);
          }
          else
            result = mlw.at (method.name)->fit (target, input.landmarks);
          const double seconds = secondsSince (t);
          const FitErrors errors = measureFitErrors (face, result, truth_search, scan_search, region);
          const std::vector<double> truth = selectErrors (errors.ground_truth_error, errors.evaluated);
          const std::vector<double> detail = selectErrors (errors.ground_truth_error, errors.evaluated, &errors.detail);
          const std::vector<double> truth_all = selectErrors (errors.ground_truth_error, errors.evaluated_all);
          const std::vector<double> truth_with_data = selectErrors (errors.ground_truth_error, errors.evaluated_with_data);
          const std::vector<double> data = selectErrors (errors.data_distance, errors.evaluated);
          const ErrorSummary a = summariseErrors (truth), d = summariseErrors (detail), all = summariseErrors (truth_all),
                             b = summariseErrors (data), w = summariseErrors (truth_with_data);
          scans_csv << model_expression << ',' << seconds << ',' << a.count << ',' << a.median << ',' << a.below_1mm << ','
                    << d.below_1mm << ',' << all.count << ',' << all.median << ',' << all.below_1mm << ',' << b.median
                    << ',' << b.below_1mm << ',' << result.similarity.scale << ',' << entry.scale << ',' << w.count << ','
                    << w.below_1mm << ",\n";
          pool.scale_errors.push_back (std::abs (result.similarity.scale / entry.scale - 1.0));
          pool.truth.insert (pool.truth.end (), truth.begin (), truth.end ());
          pool.truth_detail.insert (pool.truth_detail.end (), detail.begin (), detail.end ());
          pool.truth_all.insert (pool.truth_all.end (), truth_all.begin (), truth_all.end ());
          pool.truth_with_data.insert (pool.truth_with_data.end (), truth_with_data.begin (), truth_with_data.end ());
          pool.data.insert (pool.data.end (), data.begin (), data.end ());
          pool.seconds.push_back (seconds);
          if (arguments.vertex_files) {
            const fs::path directory = output / "vertices" / set_name;
            fs::create_directories (directory);
            writeFileAtomically ((directory / (scan_name + "." + method.name + ".csv")).string (),
                                 formatFitErrorsCsv (errors));
          }
          log (set_name + " " + std::to_string (s + 1) + "/" + std::to_string (entries.size ()) + " " + scan_name + " " +
               method.name + ": " + percent (a.below_1mm) + " % under 1 mm (detail " + percent (d.below_1mm) +
               " %), median " + millimetres (a.median) + " mm, " + millimetres (seconds) + " s");
        }
        catch (const MlwException& error) {
          // One scan the method cannot fit is a result, not the end of the evaluation.
          ++pool.failures;
          std::string message = error.what ();
          std::replace (message.begin (), message.end (), ',', ';');
          std::replace (message.begin (), message.end (), '\n', ' ');
          scans_csv << model_expression << ",,,,,,,,,,,,,,," << message << "\n";
          log (set_name + " " + scan_name + " " + method.name + ": failed: " + error.what ());
        }
      }
    }

    markdown << "## " << set_name << " (" << entries.size () << " scans, " << set_dir << ")\n\n"
             << "| method | % < 1 mm (ground truth) | % < 1 mm, detail region | % < 1 mm, all unmasked | % < 1 mm, with "
                "data | median (mm) | mean (mm) | median, all unmasked (mm) | median, with data (mm) | distance to data: "
                "median (mm) | % < 1 mm to data | scale error: max (%) | median fit time (s) | failed |\n"
             << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Method& method : methods) {
      const Pool& pool = pools[method.name];
      const ErrorSummary a = summariseErrors (pool.truth), d = summariseErrors (pool.truth_detail),
                         all = summariseErrors (pool.truth_all), b = summariseErrors (pool.data),
                         with_data = summariseErrors (pool.truth_with_data);
      // The median: the first fit of a fitter also builds its one-time tables (smoothing stencils).
      const double mean_seconds = summariseErrors (pool.seconds).median;
      summary_csv << set_name << ',' << method.name << ',' << pool.scans << ',' << pool.failures << ',' << a.count << ','
                  << a.median << ',' << a.mean << ',' << a.below_1mm << ',' << d.below_1mm << ',' << all.below_1mm << ','
                  << b.median << ',' << b.below_1mm << ',' << mean_seconds << ',' << all.median << ','
                  << summariseErrors (pool.scale_errors).median << ',' << with_data.count << ',' << with_data.median << ','
                  << with_data.below_1mm << '\n';
      markdown << "| " << method.title << " | " << percent (a.below_1mm) << " | " << percent (d.below_1mm) << " | "
               << percent (all.below_1mm) << " | " << percent (with_data.below_1mm) << " | " << millimetres (a.median)
               << " | " << millimetres (a.mean) << " | " << millimetres (all.median) << " | "
               << millimetres (with_data.median) << " | " << millimetres (b.median) << " | " << percent (b.below_1mm) << " | "
               << (pool.scale_errors.empty () ? std::string ("n/a")
                                              : percent (*std::max_element (pool.scale_errors.begin (), pool.scale_errors.end ())))
               << " | " << std::fixed << std::setprecision (1)
               << mean_seconds << std::defaultfloat << " | " << pool.failures << " |\n";
      outcome.curves.push_back ({set_name, method.title, false, thresholds, cumulativeErrorCurve (pool.truth, thresholds)});
      outcome.curves.push_back (
        {set_name, method.title, true, thresholds, cumulativeErrorCurve (pool.truth_detail, thresholds)});
    }
    markdown << "\n";
  }
  if (hold_out)
    markdown << "Leave-one-expression-out: the MLW model, the global multilinear model and the local wavelet PCA were "
                "trained on the default database without "
             << arguments.hold_out_expression << "01.." << arguments.hold_out_expression
             << "04, and only the sets' " << arguments.hold_out_expression
             << " scans were fitted; the local PCA, which has no model of that expression, was given NE00.\n\n";
  if (arguments.local_pca_expression == "neutral")
    markdown << "Local wavelet PCA: told nothing of the expression (the neutral model NE00 for every scan), as for a "
                "scan without an expression label. ";
  else if (arguments.local_pca_expression == "intensity")
    markdown << "Local wavelet PCA: given the scan's expression and its true intensity, mapped to the nearest training "
                "label (NE00 for the neutral or an apex fraction under 1/8, else CODE0k with k = round (4 fraction), "
                "clamped to 1..4): more than real data tell. ";
  else
    markdown << "Local wavelet PCA: given the scan's expression label only (as a Bosphorus file name gives it), "
                "modelled by that expression's apex training level (NE00, else CODE04); for an unseen expression, "
                "which has no label, the training label whose generic displacement is nearest to the scan's "
                "(the manifest's nearest_label: an oracle that favours the baseline). ";
  markdown << "Global multilinear: normal test " << millimetres (arguments.global_normal_angle_deg).substr (0, millimetres (arguments.global_normal_angle_deg).find ('.'))
           << " degrees (the authors' fitter); the local PCA uses the first launch config's options.\n";
  outcome.markdown = markdown.str ();
  writeFileAtomically ((output / "fit_scans.csv").string (), scans_csv.str ());
  writeFileAtomically ((output / "fit_summary.csv").string (), summary_csv.str ());
  writeFileAtomically ((output / "fit_summary.md").string (), outcome.markdown);
  return outcome;
}

} // namespace mlw_app
