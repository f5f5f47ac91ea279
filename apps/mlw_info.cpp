// mlw_info: prints a summary of a model file.
#include "app_support.h"

#include <pcl/mlwave/io/model_io.h>

#include <filesystem>
#include <iostream>

using namespace pcl::mlwave;

int
main (int argc, char** argv)
{
  CLI::App app {"mlw_info: summarise a pcl_mlwave model file", "mlw_info"};
  app.footer (mlw_app::standardFooter ());
  std::string path, positional;
  CLI::Option* model = mlw_app::addModelOption (app, path);
  // The model as the one positional argument too, as in `mlw_info models/default.mlw.gz`.
  CLI::Option* bare = app.add_option ("model", positional, "the model file, as -m gives it")->excludes (model);
  app.callback ([&] {
    if (model->count () == 0 && bare->count () == 0)
      throw CLI::RequiredError (std::string ("--model"));
  });
  if (const auto done = mlw_app::parse (app, argc, argv))
    return *done;
  if (path.empty ())
    path = positional;
  return mlw_app::run ("mlw_info", [&] {
    const MultilinearWaveletModel model = loadModel (path);
    const FaceTemplate& face = model.getFaceTemplate ();
    const SubdivisionHierarchy& hierarchy = model.getHierarchy ();
    std::cout << path << " (" << std::filesystem::file_size (path) << " bytes)\n"
              << "  model           multilinear wavelet, " << toString (model.getBasis ()) << " basis\n"
              << "  hierarchy       " << hierarchy.numLevels () << " levels, vertices per level:";
    for (int l = 0; l < hierarchy.numLevels (); ++l)
      std::cout << " " << hierarchy.numVertices (l);
    std::cout << "\n  coefficients    " << model.numCoefficients () << " multilinear models, ranks " << model.identityRank ()
              << " (identity) x " << model.expressionRank () << " (expression)\n"
              << "  trained on      " << model.numTrainingIdentities () << " identities x "
              << model.numTrainingExpressions () << " expressions\n"
              << "  template grid   " << face.grid ().rows << " x " << face.grid ().cols << ", " << face.numUnmasked ()
              << " vertices with data, " << face.landmarks ().size () << " landmarks, " << face.regions ().size ()
              << " regions\n"
              << "  synthesis basis " << model.getSynthesisBasis ().nnz () << " weights\n"
              << "  unit            " << toString (model.getUnit ()) << "\n";
    for (const auto& [key, value] : model.getMetadata ())
      std::cout << "  " << key << std::string (key.size () < 16 ? 16 - key.size () : 1, ' ') << value << "\n";
    return 0;
  });
}
