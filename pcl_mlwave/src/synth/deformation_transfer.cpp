#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/deformation_transfer.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SparseCholesky>

#include <vector>

namespace pcl {
namespace mlwave {

namespace {
/** Sumner's frame of a triangle: two edges and the scaled normal that makes it invertible. */
Eigen::Matrix3d
triangleFrame (const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d cross = e1.cross (e2);
  const double length = cross.norm ();
  Eigen::Matrix3d frame;
  frame << e1, e2, (length > 0.0 ? Eigen::Vector3d (cross / std::sqrt (length)) : Eigen::Vector3d::Zero ());
  return frame;
}
} // namespace

struct DeformationTransfer::Impl
{
  Eigen::Matrix3Xd source_neutral;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Eigen::Matrix3d> inverse_source_frames;
  double anchor_weight = 0.0;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
};

DeformationTransfer::DeformationTransfer (const Eigen::Matrix3Xd& source_neutral, const PolygonList& faces,
                                          double anchor_weight)
: impl_ (std::make_unique<Impl> ())
{
  if (!(anchor_weight > 0.0))
    throw InvalidInputError ("deformation transfer needs a positive anchor weight");
  const Eigen::Index n = source_neutral.cols ();
  impl_->source_neutral = source_neutral;
  impl_->anchor_weight = anchor_weight;
  for (std::size_t f = 0; f < faces.size (); ++f) {
    const PolygonView polygon = faces[f];
    for (std::size_t k = 1; k + 1 < polygon.size (); ++k) {
      const Eigen::Vector3i triangle (polygon[0], polygon[k], polygon[k + 1]);
      if (triangle.minCoeff () < 0 || triangle.maxCoeff () >= n)
        throw InvalidInputError ("deformation transfer: face " + std::to_string (f) + " indexes outside the mesh");
      const Eigen::Matrix3d frame =
        triangleFrame (source_neutral.col (triangle[0]), source_neutral.col (triangle[1]), source_neutral.col (triangle[2]));
      Eigen::Matrix3d inverse;
      bool invertible = false;
      frame.computeInverseWithCheck (inverse, invertible);
      if (!invertible)
        continue;  // a degenerate triangle carries no deformation
      impl_->triangles.push_back (triangle);
      impl_->inverse_source_frames.push_back (inverse);
    }
  }
  // Normal equations of sum over triangle edges ||(x_b - x_a) - target edge||^2 + w ||x - anchor||^2.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve (impl_->triangles.size () * 12 + static_cast<std::size_t> (n));
  for (const Eigen::Vector3i& t : impl_->triangles)
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      entries.emplace_back (a, a, 1.0);
      entries.emplace_back (b, b, 1.0);
      entries.emplace_back (a, b, -1.0);
      entries.emplace_back (b, a, -1.0);
    }
  for (Eigen::Index v = 0; v < n; ++v)
    entries.emplace_back (static_cast<int> (v), static_cast<int> (v), anchor_weight);
  Eigen::SparseMatrix<double> system (n, n);
  system.setFromTriplets (entries.begin (), entries.end ());
  impl_->solver.compute (system);
  if (impl_->solver.info () != Eigen::Success)
    throw InvalidInputError ("deformation transfer: the system could not be factorised");
}

DeformationTransfer::~DeformationTransfer () = default;

Eigen::Matrix3Xd
DeformationTransfer::transfer (const Eigen::Matrix3Xd& source_deformed, const Eigen::Matrix3Xd& target_neutral) const
{
  const Eigen::Index n = impl_->source_neutral.cols ();
  if (source_deformed.cols () != n || target_neutral.cols () != n)
    throw InvalidInputError ("deformation transfer: shapes of " + std::to_string (source_deformed.cols ()) + " and " +
                             std::to_string (target_neutral.cols ()) + " vertices for a mesh of " + std::to_string (n));
  // Right-hand side: divergence of the wanted edges plus the anchors (rows = vertices, cols = x y z).
  Eigen::MatrixXd rhs = (impl_->anchor_weight * (target_neutral + source_deformed - impl_->source_neutral)).transpose ();
  for (std::size_t j = 0; j < impl_->triangles.size (); ++j) {
    const Eigen::Vector3i& t = impl_->triangles[j];
    const Eigen::Matrix3d gradient =
      triangleFrame (source_deformed.col (t[0]), source_deformed.col (t[1]), source_deformed.col (t[2])) *
      impl_->inverse_source_frames[j];
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      const Eigen::Vector3d wanted = gradient * (target_neutral.col (b) - target_neutral.col (a));
      rhs.row (b) += wanted.transpose ();
      rhs.row (a) -= wanted.transpose ();
    }
  }
  return impl_->solver.solve (rhs).transpose ();
}

} // namespace mlwave
} // namespace pcl
