#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/deformation_transfer.h>
#include <pcl/mlwave/synth/ict_face_kit.h>

#include "test_support.h"

#include <Eigen/Geometry>

using namespace pcl::mlwave;

namespace {
/** A curved n x n quad patch (a paraboloid cap). */
void
makePatch (int n, Eigen::Matrix3Xd& vertices, PolygonList& faces)
{
  vertices.resize (3, n * n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double x = c - 0.5 * (n - 1), y = r - 0.5 * (n - 1);
      vertices.col (r * n + c) << x, y, 0.05 * (x * x + y * y);
    }
  faces.clear ();
  for (int r = 0; r + 1 < n; ++r)
    for (int c = 0; c + 1 < n; ++c)
      faces.add ({r * n + c, r * n + c + 1, (r + 1) * n + c + 1, (r + 1) * n + c});
}

/** A smooth local bump, like an expression acting on part of the face. */
Eigen::Matrix3Xd
bump (const Eigen::Matrix3Xd& vertices)
{
  Eigen::Matrix3Xd delta = Eigen::Matrix3Xd::Zero (3, vertices.cols ());
  for (Eigen::Index v = 0; v < vertices.cols (); ++v) {
    const double r2 = vertices.col (v).head<2> ().squaredNorm ();
    delta.col (v) << 0.3 * std::exp (-r2 / 4.0), 0.0, 1.5 * std::exp (-r2 / 4.0);
  }
  return delta;
}

Eigen::Matrix3Xd
centred (const Eigen::Matrix3Xd& x)
{
  return x.colwise () - x.rowwise ().mean ();
}
} // namespace

TEST (DeformationTransfer, OntoItsOwnSourceReproducesTheDeformationExactly)
{
  Eigen::Matrix3Xd source;
  PolygonList faces;
  makePatch (9, source, faces);
  const DeformationTransfer transfer (source, faces);
  const Eigen::Matrix3Xd deformed = source + bump (source);
  EXPECT_LT ((transfer.transfer (deformed, source) - deformed).cwiseAbs ().maxCoeff (), 1e-9);
}

TEST (DeformationTransfer, ScalesTheDisplacementWithTheTargetsSize)
{
  Eigen::Matrix3Xd source;
  PolygonList faces;
  makePatch (9, source, faces);
  const DeformationTransfer transfer (source, faces);
  const Eigen::Matrix3Xd deformed = source + bump (source);
  const Eigen::Matrix3Xd result = transfer.transfer (deformed, 2.0 * source);
  // Up to translation (fixed by the weak anchors), a face twice the size deforms twice as much.
  EXPECT_LT ((centred (result) - centred (2.0 * deformed)).cwiseAbs ().maxCoeff (), 1e-2);
}

TEST (DeformationTransfer, CarriesARotationOntoAnotherShape)
{
  Eigen::Matrix3Xd source;
  PolygonList faces;
  makePatch (7, source, faces);
  const DeformationTransfer transfer (source, faces);
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd (0.3, Eigen::Vector3d (1, 2, 0.5).normalized ()).toRotationMatrix ();
  Eigen::Matrix3Xd target = source;
  target.row (2) *= 3.0;  // a deeper cap
  const Eigen::Matrix3Xd result = transfer.transfer (rotation * source, target);
  EXPECT_LT ((centred (result) - rotation * centred (target)).cwiseAbs ().maxCoeff (), 2e-2);
}

TEST (DeformationTransfer, RejectsMismatchedShapes)
{
  Eigen::Matrix3Xd source;
  PolygonList faces;
  makePatch (4, source, faces);
  const DeformationTransfer transfer (source, faces);
  EXPECT_THROW (transfer.transfer (source.leftCols (5), source), InvalidInputError);
  EXPECT_THROW (DeformationTransfer (source, faces, 0.0), InvalidInputError);
}

TEST (IctFaceKit, LoadsTheFaceRegionInMillimetresAndTransfersAnExpressionPerIdentity)
{
  if (!test::haveIct ())
    GTEST_SKIP () << "ICT-FaceKit not found at " << MLW_ICT_DIR;
  IctFaceKit::Options options;
  options.identity_modes = 3;
  options.expressions = {"jawOpen", "mouthSmile_L"};
  const IctFaceKit kit = IctFaceKit::load (std::string (MLW_ICT_DIR), options);
  const Mesh& neutral = kit.getNeutral ();
  EXPECT_EQ (neutral.numVertices (), 9409);
  EXPECT_EQ (neutral.numFaces (), 9230u);
  // A face is about 150 mm tall and wide: the cm -> mm conversion happened.
  const Eigen::Vector3d extent = neutral.vertices.rowwise ().maxCoeff () - neutral.vertices.rowwise ().minCoeff ();
  EXPECT_GT (extent.x (), 100.0);
  EXPECT_LT (extent.x (), 300.0);
  EXPECT_THROW (kit.getExpressionDelta ("frown"), InvalidInputError);

  const DeformationTransfer transfer (neutral.vertices, neutral.faces);
  const Eigen::Matrix3Xd& jaw = kit.getExpressionDelta ("jawOpen");
  const Eigen::Matrix3Xd identity = kit.identityShape (Eigen::Vector3d (2.0, -2.0, 1.5));
  const Eigen::Matrix3Xd transferred = transfer.transfer (neutral.vertices + jaw, identity) - identity;
  // The transferred delta is the same motion, not the same numbers: close in shape, different in detail.
  const double correlation = (transferred.array () * jaw.array ()).sum () / (transferred.norm () * jaw.norm ());
  EXPECT_GT (correlation, 0.9);
  EXPECT_GT ((transferred - jaw).cwiseAbs ().maxCoeff (), 0.05);
  EXPECT_GT (jaw.cwiseAbs ().maxCoeff (), 5.0);  // jawOpen moves the chin by centimetres
}
