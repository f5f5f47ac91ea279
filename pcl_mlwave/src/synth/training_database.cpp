#include "../parallel_for.h"
#include "../progress_reporter.h"
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/seeded_random.h>
#include <pcl/mlwave/synth/training_database.h>


namespace pcl {
namespace mlwave {

Eigen::VectorXd
syntheticIdentityCoefficients (std::uint64_t seed, int index, int modes)
{
  SeededRandom random = SeededRandom::stream (seed, static_cast<std::uint64_t> (index));
  Eigen::VectorXd coefficients (modes);
  for (int k = 0; k < modes; ++k)
    coefficients[k] = random.normal ();
  return coefficients;
}

TrainingDatabase
makeTrainingDatabase (const FaceGenerator& generator, const ExpressionRecipes& recipes, const GridResampler& resampler,
                      int identities, std::uint64_t seed, int first_identity, const ProgressCallback& progress,
                      unsigned threads)
{
  const Eigen::Index template_vertices = resampler.numTemplateVertices ();
  if (generator.getKit ().getNeutral ().numVertices () < template_vertices)
    throw InvalidInputError ("the generator's face region has fewer vertices than the resampling template");
  if (identities < 1)
    throw InvalidInputError ("a training database needs at least one identity");
  TrainingDatabase database;
  database.identities = identities;
  database.expression_labels = recipes.bu3dfeLabels ();
  database.expressions = static_cast<int> (database.expression_labels.size ());
  const int modes = generator.getKit ().numIdentityModes ();
  database.identity_coefficients.resize (identities, modes);
  const Eigen::Index grid_vertices = resampler.grid ().numVertices ();
  database.grid_shapes.resize (grid_vertices, 3 * identities * database.expressions);

  detail::ProgressReporter bar (progress, "generating", static_cast<std::size_t> (identities), "identities");
  detail::parallelFor (identities, threads, [&] (int i) {
    const Eigen::VectorXd coefficients = syntheticIdentityCoefficients (seed, first_identity + i, modes);
    database.identity_coefficients.row (i) = coefficients.transpose ();
    for (int e = 0; e < database.expressions; ++e) {
      const auto [code, fraction] = recipes.parseLabel (database.expression_labels[static_cast<std::size_t> (e)]);
      const Eigen::Matrix3Xd face = generator.face (coefficients, recipes.blendWeights (code, fraction));
      database.grid_shapes.middleCols (3 * (static_cast<Eigen::Index> (i) * database.expressions + e), 3) =
        resampler.resample (Eigen::Matrix3Xd (face.leftCols (template_vertices))).transpose ();
    }
    bar.advance ();
  });
  return database;
}

} // namespace mlwave
} // namespace pcl
