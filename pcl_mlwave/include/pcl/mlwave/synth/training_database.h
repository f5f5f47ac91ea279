#pragma once

#include <pcl/mlwave/template/grid_resampler.h>
#include <pcl/mlwave/common/progress.h>
#include <pcl/mlwave/synth/expression_recipes.h>
#include <pcl/mlwave/synth/face_generator.h>
#include <pcl/mlwave/model/training_database.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The N(0, 1) coefficients of synthetic identity \a index for \a seed (\a modes of them); the
  * same for a given (seed, index) whatever else is generated, so that test sets can hold identities out. */
Eigen::VectorXd
syntheticIdentityCoefficients (std::uint64_t seed, int index, int modes);

/** \brief Generates identities [first_identity, first_identity + identities) of \a seed in all 25 BU-3DFE
  * expressions of \a recipes with \a generator, and resamples them with \a resampler (whose template is a
  * prefix of the generator's face region, e.g. the ICT narrow face in the full face region).
  * Multi-threaded over identities on \a threads threads (0: all cores); deterministic. \a progress is told of
  * each identity generated. */
TrainingDatabase
makeTrainingDatabase (const FaceGenerator& generator, const ExpressionRecipes& recipes, const GridResampler& resampler,
                      int identities, std::uint64_t seed, int first_identity = 0,
                      const ProgressCallback& progress = {}, unsigned threads = 0);

} // namespace mlwave
} // namespace pcl
