#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/surface_alignment.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

using namespace pcl::mlwave;

namespace {

/** A face-sized height field (mm) with a bump and ripples, so that no rotation or shift maps it onto itself. */
Mesh
bumpyField ()
{
  const int n = 61;
  Mesh mesh;
  mesh.vertices.resize (3, n * n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double x = -60.0 + 2.0 * c, y = -60.0 + 2.0 * r;
      const double z = 30.0 * std::exp (-(x * x + 0.6 * y * y) / 900.0) + 4.0 * std::sin (x / 9.0) + 3.0 * std::cos (y / 13.0 + 0.4);
      mesh.vertices.col (r * n + c) = Eigen::Vector3d (x, y, z);
    }
  for (int r = 0; r + 1 < n; ++r)
    for (int c = 0; c + 1 < n; ++c)
      mesh.faces.add ({r * n + c, r * n + c + 1, (r + 1) * n + c + 1, (r + 1) * n + c});
  return mesh;
}

/** The field's inner vertices: points that lie on it, away from its border. */
Eigen::Matrix3Xd
innerPoints (const Mesh& mesh)
{
  Eigen::Matrix3Xd points (3, mesh.vertices.cols ());
  Eigen::Index count = 0;
  for (Eigen::Index i = 0; i < mesh.vertices.cols (); ++i)
    if (mesh.vertices.col (i).head<2> ().cwiseAbs ().maxCoeff () < 40.0)
      points.col (count++) = mesh.vertices.col (i);
  points.conservativeResize (3, count);
  return points;
}

SimilarityTransform
tilt (double degrees, const Eigen::Vector3d& axis, const Eigen::Vector3d& shift, double scale = 1.0)
{
  SimilarityTransform transform;
  transform.rotation = Eigen::AngleAxisd (degrees * M_PI / 180.0, axis.normalized ()).toRotationMatrix ();
  transform.translation = shift;
  transform.scale = scale;
  return transform;
}

} // namespace

TEST (SurfaceAlignment, UndoesAKnownRigidMotionOfPointsOnTheSurface)
{
  const Mesh field = bumpyField ();
  const TriangleMeshSearch search (field);
  const SimilarityTransform moved = tilt (6.0, Eigen::Vector3d (1, 2, 0.5), Eigen::Vector3d (3.0, -2.0, 1.5));
  const Eigen::Matrix3Xd points = moved.apply (innerPoints (field));

  const SurfaceAlignment alignment = alignToSurface (points, field, search);
  EXPECT_TRUE (alignment.converged);
  // The alignment is the inverse motion: its rotation 6 degrees, and the points land on the surface.
  EXPECT_LT (rotationAngleDeg (alignment.transform.rotation, moved.rotation.transpose ()), 0.01);
  EXPECT_NEAR (rotationAngleDeg (alignment.transform.rotation, Eigen::Matrix3d::Identity ()), 6.0, 0.01);
  EXPECT_DOUBLE_EQ (alignment.transform.scale, 1.0);
  EXPECT_LT (alignment.rms_mm, 0.01);
  EXPECT_LT ((alignment.transform.apply (points) - innerPoints (field)).colwise ().norm ().maxCoeff (), 0.05);
}

TEST (SurfaceAlignment, IgnoresPointsFarFromTheSurfaceAndKeepsTheStartsScale)
{
  const Mesh field = bumpyField ();
  const TriangleMeshSearch search (field);
  const SimilarityTransform moved = tilt (4.0, Eigen::Vector3d (0, 1, 0.2), Eigen::Vector3d (1.0, 1.0, -1.0));
  const Eigen::Matrix3Xd on_surface = innerPoints (field);
  // An occluder: a sheet 30 mm in front of a quarter of the points.
  Eigen::Matrix3Xd points (3, on_surface.cols () + 400);
  points.leftCols (on_surface.cols ()) = on_surface;
  for (int i = 0; i < 400; ++i)
    points.col (on_surface.cols () + i) = Eigen::Vector3d (-20.0 + (i % 20) * 2.0, -20.0 + (i / 20) * 2.0, 70.0);
  // The points are in cm: the start scale 10 turns them into the surface's mm.
  const Eigen::Matrix3Xd in_cm = moved.apply (points) / 10.0;
  SimilarityTransform start;
  start.scale = 10.0;

  const SurfaceAlignment alignment = alignToSurface (in_cm, field, search, start);
  EXPECT_DOUBLE_EQ (alignment.transform.scale, 10.0);
  EXPECT_LT (rotationAngleDeg (alignment.transform.rotation, moved.rotation.transpose ()), 0.01);
  EXPECT_EQ (alignment.pairs, static_cast<std::size_t> (on_surface.cols ()));
}

TEST (SurfaceAlignment, EstimatesTheScaleWhenAsked)
{
  const Mesh field = bumpyField ();
  const TriangleMeshSearch search (field);
  const SimilarityTransform moved = tilt (3.0, Eigen::Vector3d (1, 0, 1), Eigen::Vector3d (0.5, 0.0, 1.0), 1.04);
  const Eigen::Matrix3Xd points = moved.apply (innerPoints (field));
  SurfaceAlignmentOptions options;
  options.estimate_scale = true;
  const SurfaceAlignment alignment = alignToSurface (points, field, search, SimilarityTransform (), options);
  EXPECT_NEAR (alignment.transform.scale, 1.0 / 1.04, 1e-4);
  EXPECT_LT (rotationAngleDeg (alignment.transform.rotation, moved.rotation.transpose ()), 0.02);
}

TEST (SurfaceAlignment, RefusesPointsThatDoNotReachTheSurface)
{
  const Mesh field = bumpyField ();
  const TriangleMeshSearch search (field);
  const Eigen::Matrix3Xd far = (innerPoints (field).array () + 500.0).matrix ();
  EXPECT_THROW (alignToSurface (far, field, search), InvalidInputError);
  SurfaceAlignmentOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW (alignToSurface (innerPoints (field), field, search, SimilarityTransform (), bad), InvalidInputError);
}
