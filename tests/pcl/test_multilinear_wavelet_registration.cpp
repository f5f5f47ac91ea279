#include "fitting/small_model.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/registration/multilinear_wavelet_registration.h>

#include <pcl/point_types.h>

#include <gtest/gtest.h>

namespace {

using namespace pcl::mlwave;

template <typename PointT> typename pcl::PointCloud<PointT>::Ptr
cloudOf (const FittingTarget& target)
{
  auto cloud = std::make_shared<pcl::PointCloud<PointT>> ();
  for (Eigen::Index i = 0; i < target.size (); ++i) {
    PointT point;
    point.getVector3fMap () = target.points ().col (i).cast<float> ();
    cloud->push_back (point);
  }
  return cloud;
}

/** A clean scan of a random face of the small model under the known similarity, with exact landmarks. */
struct KnownFaceScan
{
  MultilinearWaveletModel::ConstPtr model;
  Eigen::Matrix3Xd shape;
  SimilarityTransform similarity;
  FittingTarget target;
  LandmarkSet landmarks;
};

KnownFaceScan
knownFaceScan (unsigned seed)
{
  const auto model = fitting_test::landmarkedModel ();
  Eigen::MatrixXd identity, expression;
  fitting_test::randomWeights (*model, 0.3, seed, identity, expression);
  const Eigen::Matrix3Xd shape = model->synthesise (identity, expression);
  const SimilarityTransform similarity = fitting_test::knownSimilarity ();
  FittingTarget target = fitting_test::cleanScan (model->getFaceTemplate (), shape, similarity);
  LandmarkSet landmarks = fitting_test::landmarksOn (model->getFaceTemplate (), shape, similarity);
  return {model, shape, similarity, std::move (target), std::move (landmarks)};
}

/** The small model's fitting options of these tests: every vertex, tau 15 mm, no landmark-stage smoothing. */
FittingOptions
smallModelOptions ()
{
  FittingOptions options;
  options.vertex_sampling_levels = -1;
  options.max_correspondence_distance = 15.0;
  options.landmark_smoothing_weight = 0.0;
  return options;
}

TEST (MultilinearWaveletRegistration, AlignsInAPclPipelineAndReportsTheSimilarity)
{
  const KnownFaceScan scan = knownFaceScan (21);
  const auto& model = scan.model;
  const Eigen::Matrix3Xd& shape = scan.shape;
  const SimilarityTransform& similarity = scan.similarity;

  // PointXYZ has no normals: the registration estimates them.
  MultilinearWaveletRegistration<pcl::PointXYZ> registration;
  registration.setModel (model);
  registration.setFittingOptions (smallModelOptions ());
  registration.setInputTarget (cloudOf<pcl::PointXYZ> (scan.target));
  registration.setTargetLandmarks (scan.landmarks);
  pcl::PointCloud<pcl::PointXYZ> output;
  registration.align (output);

  EXPECT_TRUE (registration.hasConverged ());
  const Eigen::Matrix4f expected = similarity.matrix ().cast<float> ();
  EXPECT_LT ((registration.getFinalTransformation () - expected).cwiseAbs ().maxCoeff (), 0.6f)
    << registration.getFinalTransformation ();
  const Eigen::Matrix3f linear = registration.getFinalTransformation ().topLeftCorner<3, 3> ();
  EXPECT_NEAR (linear.determinant (), std::pow (1.08, 3), 0.03);
  ASSERT_EQ (output.size (), static_cast<std::size_t> (model->getFaceTemplate ().numUnmasked ()));
  const Eigen::Matrix3Xd truth = similarity.apply (shape);
  double worst = 0.0;
  for (std::size_t i = 0; i < output.size (); ++i)
    worst = std::max (worst, (output[i].getVector3fMap ().cast<double> () - truth.col (static_cast<Eigen::Index> (i))).norm ());
  EXPECT_LT (worst, 0.8);

  const Mesh mesh = registration.getFittedMesh ();
  EXPECT_EQ (mesh.faces, model->getFaceTemplate ().faces ());
  pcl::PolygonMesh polygon_mesh;
  registration.getFittedPolygonMesh (polygon_mesh);
  EXPECT_EQ (polygon_mesh.polygons.size (), mesh.faces.size ());
  EXPECT_EQ (registration.getVertexResiduals ().size (), model->getFaceTemplate ().numVertices ());
  EXPECT_EQ (registration.getIdentityWeights ().cols (), model->numCoefficients ());
  EXPECT_FALSE (registration.getConvergenceReport ().passes.empty ());
}

TEST (MultilinearWaveletRegistration, WithoutLandmarksTheGuessIsTheSimilarity)
{
  const auto model = fitting_test::landmarkedModel ();
  const Eigen::Matrix3Xd shape = model->meanShape ();
  const SimilarityTransform similarity = fitting_test::knownSimilarity ();
  const FittingTarget target = fitting_test::cleanScan (model->getFaceTemplate (), shape, similarity);
  MultilinearWaveletRegistration<pcl::PointNormal> registration;
  registration.setModel (model);
  // The paper's schedule keeps the guess (the recommended options would refine it from the surface).
  registration.setFittingOptions (FittingOptions ());
  registration.setInputTarget (cloudOf<pcl::PointNormal> (target));  // zero normals: estimated instead
  pcl::PointCloud<pcl::PointNormal> output;
  registration.align (output, similarity.matrix ().cast<float> ());
  EXPECT_LT ((registration.getFinalTransformation () - similarity.matrix ().cast<float> ()).cwiseAbs ().maxCoeff (), 1e-4f);
  EXPECT_THROW (registration.align (output, Eigen::Matrix4f::Zero ()), pcl::mlwave::InvalidInputError);
}

TEST (MultilinearWaveletRegistration, ReportsNonConvergenceAndMapsThePclKnobsOntoTheFit)
{
  const KnownFaceScan scan = knownFaceScan (22);
  MultilinearWaveletRegistration<pcl::PointXYZ> registration;
  registration.setModel (scan.model);
  const FittingOptions options = smallModelOptions ();
  registration.setFittingOptions (options);
  // setFittingOptions sets pcl::Registration's own knobs.
  EXPECT_EQ (registration.getMaximumIterations (), options.max_solver_iterations);
  EXPECT_DOUBLE_EQ (registration.getMaxCorrespondenceDistance (), 15.0);
  registration.setInputTarget (cloudOf<pcl::PointXYZ> (scan.target));
  registration.setTargetLandmarks (scan.landmarks);

  // One Levenberg-Marquardt iteration per solve cannot bring the fit to rest.
  registration.setMaximumIterations (1);
  pcl::PointCloud<pcl::PointXYZ> output;
  registration.align (output);
  EXPECT_FALSE (registration.hasConverged ());
  for (const FitPassReport& pass : registration.getConvergenceReport ().passes)
    EXPECT_LE (pass.iterations, 1);

  const auto correspondences = [&] {
    int used = 0;
    for (std::uint8_t flag : registration.getFitResult ().vertex_has_correspondence)
      used += flag;
    return used;
  };
  registration.setMaximumIterations (10);
  registration.align (output);
  EXPECT_TRUE (registration.hasConverged ());
  const int with_tau_15 = correspondences ();
  // tau = 0.05 mm: only vertices already on the scan keep a correspondence.
  registration.setMaxCorrespondenceDistance (0.05);
  registration.align (output);
  EXPECT_LT (correspondences (), with_tau_15 / 4);
  registration.setMaxCorrespondenceDistance (-1.0);
  EXPECT_THROW (registration.align (output), pcl::mlwave::InvalidInputError);
}

TEST (MultilinearWaveletRegistration, AlignWithoutAModelIsAnError)
{
  MultilinearWaveletRegistration<pcl::PointXYZ> registration;
  EXPECT_THROW (registration.setModel (nullptr), pcl::mlwave::InvalidInputError);
  EXPECT_THROW (registration.getFittedMesh (), pcl::mlwave::InvalidInputError);
}

} // namespace
