#pragma once
// The training data layout of the model module: what MultilinearWaveletTrainer and the baselines train on, whether
// the shapes come from registered scans (registered_database.h) or from ICT-FaceKit (synth/training_database.h).

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief A registered identity x expression database resampled onto the template grid, ready for training.
  *
  * grid_shapes has one row per grid vertex (the template's row-major order) and 3 columns per shape,
  * column 3 * (i * expressions + e) + k for coordinate k of identity i in expression e: the layout
  * MultilinearWaveletTrainer::train takes.
  */
struct TrainingDatabase
{
  Eigen::MatrixXd grid_shapes;
  int identities = 0;
  int expressions = 0;
  std::vector<std::string> expression_labels;  ///< BU-3DFE labels, NE00 first
  Eigen::MatrixXd identity_coefficients;       ///< identities x ICT modes (N(0,1) draws)
};

} // namespace mlwave
} // namespace pcl
