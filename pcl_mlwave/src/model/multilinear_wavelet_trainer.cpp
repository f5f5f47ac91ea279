#include "../parallel_for.h"
#include "../progress_reporter.h"
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/multilinear_wavelet_trainer.h>

#include <vector>

namespace pcl {
namespace mlwave {

void
weightStatistics (const Eigen::MatrixXd& weights, Eigen::Ref<Eigen::VectorXd> mean, Eigen::Ref<Eigen::VectorXd> stddev)
{
  mean = weights.colwise ().mean ().transpose ();
  stddev = ((weights.rowwise () - mean.transpose ()).colwise ().squaredNorm () / static_cast<double> (weights.rows ()))
             .cwiseSqrt ()
             .transpose ();
}

MultilinearWaveletTrainer::MultilinearWaveletTrainer (SubdivisionHierarchy::ConstPtr hierarchy,
                                                      FaceTemplate::ConstPtr face_template)
: hierarchy_ (std::move (hierarchy)), face_template_ (std::move (face_template))
{
  if (!hierarchy_ || !face_template_)
    throw InvalidInputError ("the trainer needs a hierarchy and a face template");
  gridToHierarchyPermutation (*hierarchy_, face_template_->grid ());  // validates that they match
}

MultilinearWaveletModel
MultilinearWaveletTrainer::train (const Eigen::Ref<const Eigen::MatrixXd>& grid_shapes, int identities, int expressions,
                                  const Options& options, MultilinearWaveletTrainingDetails* details) const
{
  const int n = hierarchy_->numCoefficients ();
  const Eigen::Index samples = static_cast<Eigen::Index> (identities) * expressions;
  if (identities < 2 || expressions < 1 || grid_shapes.rows () != n || grid_shapes.cols () != 3 * samples)
    throw InvalidInputError ("training shapes are " + std::to_string (grid_shapes.rows ()) + " x " +
                             std::to_string (grid_shapes.cols ()) + ", expected " + std::to_string (n) + " x 3 * " +
                             std::to_string (identities) + " identities * " + std::to_string (expressions) +
                             " expressions (at least 2 identities)");
  if (!grid_shapes.allFinite ())
    throw InvalidInputError ("training shapes contain NaN or Inf");
  const int m2 = options.identity_rank, m3 = options.expression_rank;
  if (m2 < 1 || m2 > identities || m3 < 1 || m3 > expressions)
    throw InvalidInputError ("ranks (" + std::to_string (m2) + ", " + std::to_string (m3) + ") must lie in [1, " +
                             std::to_string (identities) + "] x [1, " + std::to_string (expressions) + "]");

  // D on every shape at once, rows reordered into the hierarchy's numbering first.
  const std::vector<int> order = gridToHierarchyPermutation (*hierarchy_, face_template_->grid ());
  Eigen::MatrixXd coefficients (n, grid_shapes.cols ());
  // Column by column: copying rows of a column-major matrix would stride through gigabytes.
  for (Eigen::Index j = 0; j < grid_shapes.cols (); ++j) {
    const double* source = grid_shapes.col (j).data ();
    double* target = coefficients.col (j).data ();
    for (Eigen::Index g = 0; g < n; ++g)
      target[order[static_cast<std::size_t> (g)]] = source[g];
  }
  const LiftingWavelet wavelet (hierarchy_, options.basis);
  wavelet.analyseInPlace (coefficients);

  MultilinearWaveletModel::Coefficients result;
  result.mean.resize (3, n);
  result.core.resize (3 * m2 * m3, n);
  result.identity_mean.resize (m2, n);
  result.expression_mean.resize (m3, n);
  result.identity_stddev.resize (m2, n);
  result.expression_stddev.resize (m3, n);
  if (details) {
    details->identity_weights.resize (static_cast<Eigen::Index> (identities) * m2, n);
    details->expression_weights.resize (static_cast<Eigen::Index> (expressions) * m3, n);
    if (details->want_spectra) {
      details->identity_variances.resize (std::min (identities, 3 * expressions), n);
      details->expression_variances.resize (std::min (expressions, 3 * identities), n);
    }
  }

  detail::ProgressReporter progress (options.progress, "training", static_cast<std::size_t> (n), "coefficients");
  std::vector<Eigen::MatrixXd> tensors (detail::workersFor (n, options.threads), Eigen::MatrixXd (3, samples));
  detail::parallelForWorkers (n, options.threads, [&] (int c, unsigned worker) {
    Eigen::MatrixXd& tensor = tensors[worker];
    // Coefficient c's row holds (x, y, z) per sample: a 3 x samples tensor with stride n.
    const Eigen::Map<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>> row (
      coefficients.data () + c, 3, samples, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic> (3 * n, n));
    tensor = row;
    const MultilinearModel model = MultilinearModel::train (tensor, identities, expressions, {m2, m3});
    result.mean.col (c) = model.getMean ();
    result.core.col (c) = Eigen::Map<const Eigen::VectorXd> (model.getCore ().data (), 3 * m2 * m3);
    weightStatistics (model.getIdentityBasis (), result.identity_mean.col (c), result.identity_stddev.col (c));
    weightStatistics (model.getExpressionBasis (), result.expression_mean.col (c), result.expression_stddev.col (c));
    if (details) {
      details->identity_weights.col (c) =
        Eigen::Map<const Eigen::VectorXd> (model.getIdentityBasis ().data (), model.getIdentityBasis ().size ());
      details->expression_weights.col (c) =
        Eigen::Map<const Eigen::VectorXd> (model.getExpressionBasis ().data (), model.getExpressionBasis ().size ());
      if (details->want_spectra) {
        const ModeSpectra spectra = computeModeSpectra (tensor, identities, expressions);
        details->identity_variances.col (c) = spectra.identity.array ().square ().matrix ();
        details->expression_variances.col (c) = spectra.expression.array ().square ().matrix ();
      }
    }
    progress.advance ();
  });

  MultilinearWaveletModel model (hierarchy_, options.basis, face_template_, identities, expressions, std::move (result));
  model.setMetadata ({{"model", "multilinear wavelet"},
                      {"identities", std::to_string (identities)},
                      {"expressions", std::to_string (expressions)},
                      {"identity_rank", std::to_string (m2)},
                      {"expression_rank", std::to_string (m3)},
                      {"basis", toString (options.basis)}});
  return model;
}

} // namespace mlwave
} // namespace pcl
