#pragma once

#include <pcl/mlwave/common/mesh.h>
#include <pcl/mlwave/common/similarity_transform.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <Eigen/Core>

#include <cstddef>

namespace pcl {
namespace mlwave {

/** \brief Options of alignToSurface. */
struct SurfaceAlignmentOptions
{
  int max_iterations = 50;
  /** Pairs farther apart than this (mm) are left out of a round: an occluder's rim, a hole, the far side. */
  double max_distance = 10.0;
  /** false: a rigid motion on top of the start's scale; true: the scale is estimated too. */
  bool estimate_scale = false;
  /** Stop when a round moves no point by more than this (mm). */
  double tolerance = 1e-6;
};

/** \brief The outcome of alignToSurface. */
struct SurfaceAlignment
{
  SimilarityTransform transform;  ///< points -> surface
  double rms_mm = 0.0;            ///< point-to-plane, of the pairs of the last round, before its step
  std::size_t pairs = 0;          ///< pairs of the last round
  int iterations = 0;
  bool converged = false;
};

/** \brief The transform that best lays \a points (3 x n) onto the surface of \a mesh: iterated closest points
  * from \a start, each round pairing every point with its exact closest point on the triangles (\a search, built
  * from \a mesh) and taking one Gauss-Newton step of the point-to-plane distances to the pairs' triangle planes.
  *
  * It says how far a placed face lies from where a reference surface is: the ground truth in the evaluations,
  * where the rotation of the result is a fitted face's pose error, free of how the fit split that pose between its
  * similarity and its shape. Throws InvalidInputError when fewer than 6 points pair with the surface.
  */
SurfaceAlignment
alignToSurface (const Eigen::Matrix3Xd& points, const Mesh& mesh, const TriangleMeshSearch& search,
                const SimilarityTransform& start = SimilarityTransform (),
                const SurfaceAlignmentOptions& options = SurfaceAlignmentOptions ());

} // namespace mlwave
} // namespace pcl
