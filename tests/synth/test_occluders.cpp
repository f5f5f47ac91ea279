#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/occluders.h>
#include <pcl/mlwave/synth/range_scanner.h>

#include <gtest/gtest.h>

using namespace pcl::mlwave;

namespace {
/** A frontal face frame on the plane z = 0, seen by a camera looking along -z from z = +600. */
FaceFrame
frontalFace ()
{
  FaceFrame face;
  face.left_eye = {32, 35, 0};
  face.right_eye = {-32, 35, 0};
  face.nose_tip = {0, 0, 20};
  face.mouth = {0, -35, 0};
  face.view = {0, 0, -1};
  return face;
}

Mesh
facePlane ()
{
  Mesh plane;
  plane.vertices.resize (3, 4);
  plane.vertices << -100, 100, 100, -100,
                    -120, -120, 130, 130,
                    0, 0, 0, 0;
  plane.faces.add ({0, 1, 2, 3});
  return plane;
}

/** The fraction of a disc of pixels around world point \a p that sees part \a part. */
double
coverage (const RangeImage& image, const RangeCamera& camera, const Eigen::Vector3d& p, int part, int reach = 3)
{
  const Eigen::Vector3d local = camera.rotation.transpose () * (p - camera.position);
  const double col = local.x () / local.z () * camera.focal_px + 0.5 * (camera.cols - 1);
  const double row = local.y () / local.z () * camera.focal_px + 0.5 * (camera.rows - 1);
  int hits = 0, total = 0;
  for (int r = -reach; r <= reach; ++r)
    for (int c = -reach; c <= reach; ++c) {
      const std::size_t pixel = static_cast<std::size_t> (std::lround (row) + r) * static_cast<std::size_t> (camera.cols) +
                                static_cast<std::size_t> (std::lround (col) + c);
      ++total;
      hits += image.part[pixel] == part;
    }
  return static_cast<double> (hits) / total;
}
} // namespace

TEST (Occluders, EachTypeCoversItsRegionAndLeavesTheOthers)
{
  const FaceFrame face = frontalFace ();
  const RangeCamera camera = RangeCamera::lookingAt ({0, 0, 0}, face.view, {0, 1, 0}, 600.0, 1.0, 260, 300);
  const Eigen::Vector3d forehead = 0.5 * (face.left_eye + face.right_eye) + Eigen::Vector3d (0, 40, 0);
  struct Case { Occlusion type; Eigen::Vector3d covered, free; };
  for (const Case& c : {Case {Occlusion::Eye, face.left_eye, face.mouth}, Case {Occlusion::Mouth, face.mouth, face.right_eye},
                        Case {Occlusion::Hair, forehead, face.mouth}}) {
    SeededRandom random (11);
    RangeScanner scanner;
    scanner.addSurface (facePlane (), 0);
    scanner.addSurface (makeOccluder (c.type, face, random), 1);
    const RangeImage image = scanner.scan (camera);
    EXPECT_GT (coverage (image, camera, c.covered, 1, 12), 0.3) << toString (c.type);
    EXPECT_EQ (coverage (image, camera, c.free, 1, 12), 0.0) << toString (c.type);
  }
}

TEST (Occluders, GlassesFrameTheEyesAndLensesCoverThem)
{
  const FaceFrame face = frontalFace ();
  SeededRandom random (5);
  SeededRandom same = random;
  const Mesh frame = makeOccluder (Occlusion::Glasses, face, random);
  const Mesh lenses = makeGlassesLenses (face, same);
  frame.validate ("glasses");
  lenses.validate ("lenses");
  const RangeCamera camera = RangeCamera::lookingAt ({0, 0, 0}, face.view, {0, 1, 0}, 600.0, 1.0, 260, 300);
  RangeScanner scanner;
  scanner.addSurface (facePlane (), 0);
  scanner.addSurface (frame, 1);
  scanner.addSurface (lenses, 2);
  const RangeImage image = scanner.scan (camera);
  EXPECT_GT (coverage (image, camera, face.left_eye, 2), 0.9);   // behind the lens
  EXPECT_EQ (coverage (image, camera, face.mouth, 1), 0.0);
}

TEST (Occluders, SameSeedSameGeometry)
{
  SeededRandom a (9), b (9);
  const Mesh first = makeOccluder (Occlusion::Hair, frontalFace (), a);
  EXPECT_EQ (first, makeOccluder (Occlusion::Hair, frontalFace (), b));
  EXPECT_EQ (parseOcclusion ("glasses"), Occlusion::Glasses);
  EXPECT_THROW (parseOcclusion ("scarf"), InvalidInputError);
}
