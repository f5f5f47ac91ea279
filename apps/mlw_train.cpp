// mlw_train: learns a multilinear wavelet model from a registered face database.
//
//   mlw_train --output model.mlw [--config launch_configs/train_default.yaml]
//             [--ict DIR --identities N --seed S]           ICT-FaceKit database, generated in memory (default)
//             [--database DIR | --manifest FILE] [--impute]  registered meshes on the ICT topology
#include "app_support.h"

#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/common/launch_config.h>
#include <pcl/mlwave/model/multilinear_wavelet_trainer.h>
#include <pcl/mlwave/common/progress_bar.h>
#include <pcl/mlwave/model/registered_database.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>
#include <pcl/mlwave/synth/face_generator.h>
#include <pcl/mlwave/synth/training_database.h>

#include <chrono>

using namespace pcl::mlwave;

namespace {
double
secondsSince (std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
}
} // namespace

int
main (int argc, char** argv)
{
  CLI::App app {"mlw_train: learn a multilinear wavelet face model (Brunton, Bolkart, Wuhrer, ECCV 2014).\n"
                "Sources: an ICT-FaceKit database generated in memory (default), a BU-3DFE-layout folder or a CSV "
                "manifest of meshes registered to the ICT topology.",
                "mlw_train"};
  app.footer (mlw_app::standardFooter ());
  std::string output, config_path, ict_flag, database, manifest, basis_name = "linear",
                                                                        coupling_name = "identity_dependent";
  int identities = 100, identity_rank = 3, expression_rank = 3;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  bool impute = false, quiet = false;
  mlw_app::addOutputOption (app, output, "model file to write (.mlw or .mlw.gz)");
  mlw_app::addConfigOption (app, config_path);
  mlw_app::addIctOption (app, ict_flag);
  app.add_option ("--identities", identities, "ICT database: number of synthetic identities")->check (CLI::Range (2, 100000));
  app.add_option (mlw_app::flag::kSeed.names, seed, "ICT database: seed of the identity draws");
  mlw_app::addCouplingOption (app, coupling_name);
  auto* database_option = app.add_option ("--database", database, "BU-3DFE-layout folder of registered meshes");
  app.add_option ("--manifest", manifest, "CSV manifest 'mesh,identity,expression'")->excludes (database_option);
  app.add_flag ("--impute", impute, "fill missing identity x expression cells additively instead of failing");
  app.add_option ("--identity-rank", identity_rank, "m2, identity modes per coefficient")->check (mlw_app::atLeast (1));
  app.add_option ("--expression-rank", expression_rank, "m3, expression modes per coefficient")->check (mlw_app::atLeast (1));
  app.add_option ("--basis", basis_name, "wavelet basis: linear (reference default) or cubic");
  mlw_app::addThreadsOption (app, threads);
  mlw_app::addQuietFlag (app, quiet);
  if (const auto done = mlw_app::parse (app, argc, argv))
    return *done;

  return mlw_app::run ("mlw_train", [&] {
    if (!config_path.empty ()) {
      const LaunchConfig config = LaunchConfig::load (config_path);
      // The config supplies what the command line did not.
      const auto from = [&] (const char* flag, auto& target, auto value) {
        if (app.count (flag) == 0 && value)
          target = static_cast<std::decay_t<decltype (target)>> (*value);
      };
      from ("--identities", identities, config.getInteger ("identities"));
      from ("--seed", seed, config.getInteger ("seed"));
      from ("--identity-rank", identity_rank, config.getInteger ("identity_rank"));
      from ("--expression-rank", expression_rank, config.getInteger ("expression_rank"));
      from ("--threads", threads, config.getInteger ("threads"));
      from ("--basis", basis_name, config.getString ("basis"));
      from ("--coupling", coupling_name, config.getString ("coupling"));
      from ("--impute", impute, config.getBool ("impute"));
      for (const std::string& key : config.unusedKeys ())
        std::cerr << "mlw_train: warning: " << config_path << ": unknown parameter '" << key << "' ignored\n";
    }
    const ProgressCallback bars = quiet ? ProgressCallback () : progressBars ();
    const std::string ict = mlw_app::ictDirectory (ict_flag);
    const WaveletBasis basis = parseWaveletBasis (basis_name);
    auto start = std::chrono::steady_clock::now ();
    const IctTemplate ict_template = buildIctTemplate (ict);
    auto face_template = std::make_shared<FaceTemplate> (ict_template.face_template);
    std::cerr << "template: " << secondsSince (start) << " s\n";

    start = std::chrono::steady_clock::now ();
    TrainingDatabase data;
    std::string source;
    if (!database.empty () || !manifest.empty ()) {
      const std::vector<RegisteredShapeFile> files =
        database.empty () ? loadShapeManifest (manifest) : scanBu3dfeFolder (database);
      std::vector<std::string> report;
      data = resampleRegisteredDatabase (files, *ict_template.resampler, impute, &report, bars, threads);
      for (const std::string& line : report)
        std::cerr << "mlw_train: " << line << "\n";
      source = database.empty () ? "manifest " + manifest : "BU-3DFE folder " + database;
      std::cerr << "loading and resampling " << files.size () << " meshes: " << secondsSince (start) << " s\n";
    }
    else {
      // A config may use the older spelling ("transfer", as train_default.yaml does: kept as given, since it is
      // part of the shipped model's metadata).
      const std::string coupling = mlw_app::canonicalCoupling (coupling_name);
      if (coupling != "identity_dependent" && coupling != "additive")
        throw InvalidInputError ("--coupling must be 'identity_dependent' or 'additive', not '" + coupling_name + "'");
      const auto kit = std::make_shared<IctFaceKit> (IctFaceKit::load (ict));
      const ExpressionRecipes recipes = ExpressionRecipes::load (mlw_app::dataFile ("launch_configs/synth/expressions.yaml"));
      const FaceGenerator generator (kit, coupling_name == "additive" ? ExpressionCoupling::Additive
                                                                      : ExpressionCoupling::IdentityDependent);
      std::cerr << "loading ICT-FaceKit: " << secondsSince (start) << " s\n";
      start = std::chrono::steady_clock::now ();
      data = makeTrainingDatabase (generator, recipes, *ict_template.resampler, identities, seed, 0, bars, threads);
      source = "ICT-FaceKit, " + std::to_string (identities) + " identities, seed " + std::to_string (seed) + ", " +
               coupling_name + " expressions";
      std::cerr << "generating and resampling " << identities * data.expressions << " faces: " << secondsSince (start) << " s\n";
    }

    start = std::chrono::steady_clock::now ();
    MultilinearWaveletTrainer::Options options;
    options.identity_rank = identity_rank;
    options.expression_rank = expression_rank;
    options.basis = basis;
    options.threads = threads;
    options.progress = bars;
    MultilinearWaveletModel model =
      MultilinearWaveletTrainer (SubdivisionHierarchyFactory::defaultGrid (), face_template)
        .train (data.grid_shapes, data.identities, data.expressions, options);
    std::cerr << "training " << model.numCoefficients () << " coefficient models on " << data.identities << " x "
              << data.expressions << " shapes: " << secondsSince (start) << " s\n";
    auto metadata = model.getMetadata ();
    metadata["source"] = source;
    metadata["expression_labels"] = [&] {
      std::string labels;
      for (const std::string& label : data.expression_labels)
        labels += (labels.empty () ? "" : " ") + label;
      return labels;
    }();
    model.setMetadata (metadata);
    start = std::chrono::steady_clock::now ();
    saveModel (output, model);
    std::cerr << "writing " << output << ": " << secondsSince (start) << " s\n";
    return 0;
  });
}
