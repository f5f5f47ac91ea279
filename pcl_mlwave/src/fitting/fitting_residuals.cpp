#include "bi_laplacian_smoothing_residual.h"
#include "landmark_residual.h"
#include "point_to_plane_residual.h"
#include "temporal_residual.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <cmath>
#include <string>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

ProjectedSynthesisCost::ProjectedSynthesisCost (SynthesisedPoint point, Projection projection, Eigen::VectorXd offset)
: point_ (std::move (point)), projection_ (std::move (projection)), offset_ (std::move (offset))
{
  if (projection_.rows () != offset_.size () || projection_.rows () == 0)
    throw InvalidInputError ("fitting residual: projection and offset sizes disagree");
  if (!projection_.allFinite () || !offset_.allFinite ())
    throw InvalidInputError ("fitting residual: non-finite transform, target or weight");
  set_num_residuals (static_cast<int> (projection_.rows ()));
  *mutable_parameter_block_sizes () = point_.parameterBlockSizes ();
}

bool
ProjectedSynthesisCost::Evaluate (double const* const* parameters, double* residuals, double** jacobians) const
{
  const Eigen::Vector3d x = point_.evaluate (parameters, projection_, jacobians);
  Eigen::Map<Eigen::VectorXd> (residuals, projection_.rows ()) = projection_ * x + offset_;
  return true;
}

double
checkedSqrtWeight (double weight, const char* term)
{
  if (!(weight >= 0.0) || !std::isfinite (weight))
    throw InvalidInputError (std::string (term) + ": weight must be finite and non-negative");
  return std::sqrt (weight);
}

} // namespace fitting_detail

LandmarkResidual::LandmarkResidual (SynthesisedPoint landmark, const SimilarityTransform& similarity,
                                    const Eigen::Vector3d& target, double weight)
: ProjectedSynthesisCost (std::move (landmark),
                          fitting_detail::checkedSqrtWeight (weight, "landmark residual") * similarity.linear (),
                          std::sqrt (weight) * (similarity.translation - target))
{}

namespace {
Eigen::Vector3d
unitNormal (const Eigen::Vector3d& normal)
{
  const double length = normal.norm ();
  if (!(length > 0.0) || !std::isfinite (length))
    throw InvalidInputError ("point-to-plane residual: the normal must be finite and nonzero");
  return normal / length;
}
} // namespace

PointToPlaneResidual::PointToPlaneResidual (SynthesisedPoint vertex, const SimilarityTransform& similarity,
                                            const Eigen::Vector3d& target, const Eigen::Vector3d& normal, double weight)
: ProjectedSynthesisCost (std::move (vertex),
                          fitting_detail::checkedSqrtWeight (weight, "point-to-plane residual") *
                            (unitNormal (normal).transpose () * similarity.linear ()),
                          Eigen::VectorXd::Constant (1, std::sqrt (weight) * unitNormal (normal).dot (similarity.translation - target)))
{}

PointToPointResidual::PointToPointResidual (SynthesisedPoint vertex, const SimilarityTransform& similarity,
                                            const Eigen::Vector3d& target, double weight)
: ProjectedSynthesisCost (std::move (vertex),
                          fitting_detail::checkedSqrtWeight (weight, "point-to-point residual") * similarity.linear (),
                          std::sqrt (weight) * (similarity.translation - target))
{}

BiLaplacianSmoothingResidual::BiLaplacianSmoothingResidual (SynthesisedPoint stencil, double weight,
                                                            const Eigen::Vector3d& fixed_part)
: ProjectedSynthesisCost (std::move (stencil),
                          fitting_detail::checkedSqrtWeight (weight, "bi-Laplacian residual") * Eigen::Matrix3d::Identity (),
                          std::sqrt (weight) * fixed_part)
{}

std::unique_ptr<BiLaplacianSmoothingResidual>
BiLaplacianSmoothingResidual::atVertex (const MultilinearWaveletModel& model, const VertexCoefficientMap& map, int g,
                                        double weight)
{
  const std::vector<GridWeight> stencil = biLaplacianStencil (model.getFaceTemplate (), g);
  if (stencil.empty ())
    return nullptr;
  const std::vector<CoefficientContribution> contributions = map.contributions (stencil);
  if (contributions.empty ())
    return nullptr;
  return std::make_unique<BiLaplacianSmoothingResidual> (SynthesisedPoint (model, contributions), weight);
}

TemporalResidual::TemporalResidual (SynthesisedPoint vertex, const Eigen::Vector3d& previous, double weight)
: ProjectedSynthesisCost (std::move (vertex),
                          fitting_detail::checkedSqrtWeight (weight, "temporal residual") * Eigen::Matrix3d::Identity (),
                          -std::sqrt (weight) * previous)
{}

} // namespace mlwave
} // namespace pcl
