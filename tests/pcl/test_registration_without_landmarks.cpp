// MultilinearWaveletRegistration without setTargetLandmarks and without a guess: the face and its pose are found on
// the target (the shipped sample, turned), and a target without a face throws NoFaceError.
#include <pcl/mlwave/fitting/similarity_estimation.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>
#include <pcl/mlwave/registration/multilinear_wavelet_registration.h>

#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace pcl::mlwave;

const std::string kSample = MLW_SOURCE_DIR "/data/sample/bs000_E_HAPPY_0";

pcl::PointCloud<pcl::PointXYZ>::Ptr
cloudOf (const Eigen::Matrix3Xd& points)
{
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  for (Eigen::Index i = 0; i < points.cols (); ++i) {
    pcl::PointXYZ point;
    point.getVector3fMap () = points.col (i).cast<float> ();
    cloud->push_back (point);
  }
  return cloud;
}

TEST (RegistrationWithoutLandmarks, FindsTheFaceAndItsPoseOnATurnedTarget)
{
  const auto model = std::make_shared<const MultilinearWaveletModel> (loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz"));
  const Eigen::Matrix3d turn = Eigen::AngleAxisd (-0.7, Eigen::Vector3d (0.2, 1.0, 0.1).normalized ()).toRotationMatrix ();
  const Mesh scan = loadMesh (kSample + ".bnt.gz");

  MultilinearWaveletRegistration<pcl::PointXYZ> registration;
  registration.setModel (model);
  FittingOptions options = recommendedFittingOptions ();
  options.surface_passes = {1, 1};  // levels 0 and 1: the pose is what is tested
  registration.setFittingOptions (options);
  registration.setInputTarget (cloudOf (turn * scan.vertices));
  pcl::PointCloud<pcl::PointXYZ> output;
  registration.align (output);
  ASSERT_TRUE (registration.getAutomaticInitialisation ().has_value ());
  EXPECT_GT (registration.getAutomaticInitialisation ()->coverage, 0.5);

  // The pose against the one the sample's landmarks give (turned): a few degrees, a few percent.
  const LandmarkMapping mapping = loadLandmarkMapping (MLW_SOURCE_DIR "/launch_configs/landmarks/bosphorus.yaml");
  const SimilarityTransform truth =
    SimilarityEstimation::estimate (model->getFaceTemplate ().landmarkPositions (model->meanShape ()),
                                    mapping.apply (loadLandmarks (kSample + ".lm3"), UnmappedLandmarks::Skip))
      .transform;
  const Eigen::Matrix4d found = registration.getFinalTransformation ().cast<double> ();
  const double scale = std::cbrt (found.topLeftCorner<3, 3> ().determinant ());
  EXPECT_LT (rotationAngleDeg (found.topLeftCorner<3, 3> () / scale, turn * truth.rotation), 6.0);
  EXPECT_NEAR (scale / truth.scale, 1.0, 0.05);
  EXPECT_GT (output.size (), 10000u);
  // As fitScan: the fit redone from the 15 upper-face landmarks made symmetric about the target's mirror plane.
  EXPECT_EQ (registration.getFitResult ().report.landmarks_used, 15);

  // A target without a face: a plane.
  Eigen::Matrix3Xd plane = Eigen::Matrix3Xd::Random (3, 5000);
  plane.row (0) *= 90.0;
  plane.row (1) *= 110.0;
  plane.row (2).setZero ();
  registration.setInputTarget (cloudOf (plane));
  EXPECT_THROW (registration.align (output), NoFaceError);
}

} // namespace
