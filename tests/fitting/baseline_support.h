#pragma once

// The small fitting template with landmarks spread over the grid, and a clean target made from a face: what
// the baseline fitters' tests share.

#include "fitting/small_model.h"

#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/common/similarity_transform.h>

#include <Eigen/Geometry>

namespace fitting_test {

/** smallTemplate () with 12 single-vertex landmarks on a 3 x 4 lattice of the 9 x 13 grid. */
inline FaceTemplate::Ptr
landmarkedTemplate ()
{
  FaceTemplate::Ptr face = smallTemplate ();
  int k = 0;
  for (int r : {1, 4, 7})
    for (int c : {1, 4, 8, 11})
      face->addLandmark ("landmark_" + std::to_string (k++), {{static_cast<int> (face->grid ().index (r, c)), 1.0}});
  return face;
}

inline SimilarityTransform
baselineSimilarity ()
{
  SimilarityTransform similarity;
  similarity.scale = 1.1;
  similarity.rotation = Eigen::AngleAxisd (0.3, Eigen::Vector3d (1, 2, -1).normalized ()).toRotationMatrix ();
  similarity.translation = Eigen::Vector3d (5, -8, 20);
  return similarity;
}

/** The template's landmarks on \a vertices (scan frame). */
inline LandmarkSet
landmarksOn (const FaceTemplate& face, const Eigen::Matrix3Xd& vertices)
{
  return face.landmarkPositions (vertices);
}

} // namespace fitting_test
