#pragma once

// A small trained model for the fitting tests: a 3 x 4 base grid refined twice (9 x 13 = 117 vertices), trained
// on synthetic shapes whose identity and expression parts interact, as tests/model does.

#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/common/similarity_transform.h>
#include <pcl/mlwave/model/multilinear_wavelet_trainer.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>

#include <Eigen/Geometry>

#include <cmath>
#include <memory>
#include <random>

namespace fitting_test {

using namespace pcl::mlwave;

inline FaceTemplate::Ptr
smallTemplate (const std::vector<std::uint8_t>& mask = std::vector<std::uint8_t> (117, 0))
{
  const GridSize grid {9, 13};
  Eigen::Matrix3Xd neutral (3, grid.numVertices ());
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c)
      neutral.col (grid.index (r, c)) << c * 10.0, -r * 10.0, 0.0;
  return std::make_shared<FaceTemplate> (grid, neutral, mask);
}

inline Eigen::MatrixXd
syntheticShapes (const FaceTemplate& face_template, int identities, int expressions, unsigned seed)
{
  std::mt19937 rng (seed);
  std::normal_distribution<double> normal;
  const Eigen::Index n = face_template.numVertices ();
  Eigen::MatrixXd shapes (n, 3 * identities * expressions);
  std::vector<Eigen::Vector3d> id (identities), ex (expressions);
  for (auto& v : id) v = Eigen::Vector3d (normal (rng), normal (rng), normal (rng));
  for (auto& v : ex) v = Eigen::Vector3d (normal (rng), normal (rng), normal (rng));
  for (int i = 0; i < identities; ++i)
    for (int e = 0; e < expressions; ++e)
      for (Eigen::Index g = 0; g < n; ++g) {
        const Eigen::Vector3d p = face_template.neutral ().col (g);
        const double u = p.x () / 120.0, v = -p.y () / 80.0;
        const Eigen::Vector3d shape = p + Eigen::Vector3d (0, 0, 5.0 * std::sin (3 * u + id[i].x ()) * (1 + 0.2 * ex[e].y ())) +
                                      Eigen::Vector3d (ex[e].x () * v, id[i].y () * u * v, ex[e].z () * id[i].z () * u);
        shapes.block<1, 3> (g, 3 * (i * expressions + e)) = shape.transpose ();
      }
  return shapes;
}

/** The model (5 identities x 4 expressions, ranks 3 x 3). */
inline MultilinearWaveletModel
smallModel (FaceTemplate::ConstPtr face_template = smallTemplate ())
{
  const auto hierarchy = SubdivisionHierarchyFactory::regularGrid (3, 4, 2);
  return MultilinearWaveletTrainer (hierarchy, face_template).train (syntheticShapes (*face_template, 5, 4, 3), 5, 4, {3, 3});
}

/** Per-coefficient weights near the training distribution: mean + spread * stddev * N(0, 1). */
inline void
randomWeights (const MultilinearWaveletModel& model, double spread, unsigned seed, Eigen::MatrixXd& identity,
               Eigen::MatrixXd& expression)
{
  std::mt19937 rng (seed);
  std::normal_distribution<double> normal;
  const auto& c = model.getCoefficients ();
  identity = c.identity_mean;
  expression = c.expression_mean;
  for (Eigen::Index i = 0; i < identity.size (); ++i)
    identity.data ()[i] += spread * c.identity_stddev.data ()[i] * normal (rng);
  for (Eigen::Index i = 0; i < expression.size (); ++i)
    expression.data ()[i] += spread * c.expression_stddev.data ()[i] * normal (rng);
}

/** The small model with named landmarks (template names, left = +x as in the ICT template). */
inline MultilinearWaveletModel::ConstPtr
landmarkedModel ()
{
  FaceTemplate::Ptr face = smallTemplate ();
  const GridSize grid = face->grid ();
  const auto at = [&] (int r, int c) { return std::vector<GridWeight> {{static_cast<int> (grid.index (r, c)), 1.0}}; };
  face->addLandmark ("eye_left_outer_corner", at (2, 10));
  face->addLandmark ("eye_right_outer_corner", at (2, 2));
  face->addLandmark ("eye_left_inner_corner", at (3, 8));
  face->addLandmark ("eye_right_inner_corner", at (3, 4));
  face->addLandmark ("nose_tip", at (5, 6));
  face->addLandmark ("mouth_left_corner", at (7, 9));
  face->addLandmark ("mouth_right_corner", at (7, 3));
  face->addLandmark ("chin_middle", {{static_cast<int> (grid.index (8, 6)), 0.5}, {static_cast<int> (grid.index (8, 7)), 0.5}});
  return std::make_shared<const MultilinearWaveletModel> (fitting_test::smallModel (face));
}

inline SimilarityTransform
knownSimilarity ()
{
  SimilarityTransform similarity;
  similarity.scale = 1.08;
  similarity.rotation = Eigen::AngleAxisd (0.35, Eigen::Vector3d (0.3, 1.0, 0.2).normalized ()).toRotationMatrix ();
  similarity.translation = Eigen::Vector3d (12.0, -7.0, 40.0);
  return similarity;
}

/** A clean scan of \a shape (model frame) under \a similarity: the grid vertices and the centres of its
  * quads and edges, with exact normals, so that the surface term sees a dense sampling. */
inline FittingTarget
cleanScan (const FaceTemplate& face, const Eigen::Matrix3Xd& shape, const SimilarityTransform& similarity)
{
  const GridSize grid = face.grid ();
  std::vector<Eigen::Vector3d> points;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c)
      for (int dr = 0; dr <= 1; ++dr)
        for (int dc = 0; dc <= 1; ++dc) {
          if ((dr && r + 1 >= grid.rows) || (dc && c + 1 >= grid.cols))
            continue;
          const Eigen::Vector3d p = 0.5 * (shape.col (grid.index (r, c)) + shape.col (grid.index (r + dr, c + dc)));
          points.push_back (similarity.apply (p));
        }
  Mesh cloud;
  cloud.vertices.resize (3, static_cast<Eigen::Index> (points.size ()));
  for (std::size_t i = 0; i < points.size (); ++i)
    cloud.vertices.col (static_cast<Eigen::Index> (i)) = points[i];
  return FittingTarget::fromMesh (cloud);  // a cloud: normals estimated from neighbours
}

inline LandmarkSet
landmarksOn (const FaceTemplate& face, const Eigen::Matrix3Xd& shape, const SimilarityTransform& similarity)
{
  LandmarkSet landmarks;
  for (const Landmark& landmark : face.landmarkPositions (shape))
    landmarks.add (landmark.name, similarity.apply (landmark.position));
  return landmarks;
}

} // namespace fitting_test
