#pragma once
// The building blocks of evaluateModelQuality (model_quality.h): distances, variance curves and the bounded
// bilinear least squares of the leave-one-out reconstructions. Internal; tests/model checks them on data with known
// answers.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The mean Euclidean distance between corresponding vertices of \a a and \a b (3 x vertices) over
  * the vertices where \a mask is 0 (all when \a mask is empty). */
double
meanVertexDistance (const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b, const std::vector<std::uint8_t>& mask);

/** \brief The smallest meanVertexDistance from \a face to the shapes of \a grid_shapes (trainer layout: rows =
  * grid vertices, 3 columns per shape). */
double
nearestShapeDistance (const Eigen::Matrix3Xd& face, const Eigen::Ref<const Eigen::MatrixXd>& grid_shapes,
                      const std::vector<std::uint8_t>& mask);

/** \brief Entry k: the share of the total of \a variances held by its first k + 1 entries (all 1 when the
  * total is 0). */
Eigen::VectorXd
cumulativeVarianceFraction (const Eigen::VectorXd& variances);

/** \brief Per-weight bounds of a box (lower <= upper). */
struct WeightBounds
{
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
};

/** \brief mean +- k * spread. */
WeightBounds
boxBounds (const Eigen::VectorXd& mean, const Eigen::VectorXd& spread, double k);

/** \brief argmin of w^T H w - 2 g^T w (H symmetric positive semi-definite): the minimum-norm solution of
  * H w = g without \a bounds, the box-constrained minimum (a primal active-set method started from the clamped
  * unconstrained solution) with them. */
Eigen::VectorXd
solveQuadratic (const Eigen::MatrixXd& h, const Eigen::VectorXd& g, const WeightBounds* bounds = nullptr);

/** \brief For a bilinear model y = mean + M (w2 (x) w3) (M with columns j2 m3 + j3, as MultilinearModel's
  * core) with gram = M^T M and rhs = M^T (y - mean): the quadratic in w2 for fixed \a w3, i.e. H2 and g2
  * with || y - mean - M (w2 (x) w3) ||^2 = w2^T H2 w2 - 2 g2^T w2 + const. */
void
identitySystem (const Eigen::MatrixXd& gram, const Eigen::VectorXd& rhs, const Eigen::VectorXd& w3, Eigen::MatrixXd& h2,
                Eigen::VectorXd& g2);

/** \brief The quadratic in w3 for fixed \a w2 (see identitySystem). */
void
expressionSystem (const Eigen::MatrixXd& gram, const Eigen::VectorXd& rhs, const Eigen::VectorXd& w2, Eigen::MatrixXd& h3,
                  Eigen::VectorXd& g3);

/** \brief Options of alternatingLeastSquares. */
struct AlsOptions
{
  int iterations = 20;
  /** Stop when an iteration lowers the objective by less than this share of it. */
  double tolerance = 1e-9;
  const WeightBounds* identity_bounds = nullptr;
  const WeightBounds* expression_bounds = nullptr;
};

/** \brief Least-squares weights of a bilinear model for one target, alternating between w2 and w3 from their
  * initial values (each half step is exact, so the objective never increases). Returns the final
  * objective || y - mean - M (w2 (x) w3) ||^2 - || y - mean ||^2. */
double
alternatingLeastSquares (const Eigen::MatrixXd& gram, const Eigen::VectorXd& rhs, Eigen::VectorXd& w2,
                         Eigen::VectorXd& w3, const AlsOptions& options = AlsOptions ());

} // namespace mlwave
} // namespace pcl
