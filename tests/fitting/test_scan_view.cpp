// The scan as its sensor saw it (src/fitting/scan_view.h): the viewing axis from the normals, and the depth buffer
// that tells a hidden point from a visible one.
#include "fitting/scan_view.h"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using namespace pcl::mlwave;
using fitting_detail::DepthBuffer;

/** A 100 x 100 mm wavy height field over the xy plane, 1 mm spacing, turned by \a turn: a range scan taken along
  * turn * z. Normals from the height field's gradient, each flipped at random (a cloud's estimated normals). */
FittingTarget
turnedHeightField (const Eigen::Matrix3d& turn)
{
  std::mt19937 rng (7);
  std::bernoulli_distribution flip (0.5);
  Eigen::Matrix3Xd points (3, 101 * 101), normals (3, 101 * 101);
  Eigen::Index k = 0;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 100; ++j, ++k) {
      const double x = i - 50.0, y = j - 50.0;
      const double z = 8.0 * std::sin (x / 15.0) * std::cos (y / 20.0);
      const Eigen::Vector3d gradient (8.0 / 15.0 * std::cos (x / 15.0) * std::cos (y / 20.0),
                                      -8.0 / 20.0 * std::sin (x / 15.0) * std::sin (y / 20.0), 0.0);
      points.col (k) = turn * Eigen::Vector3d (x, y, z);
      normals.col (k) = (flip (rng) ? -1.0 : 1.0) * (turn * Eigen::Vector3d (-gradient.x (), -gradient.y (), 1.0)).normalized ();
    }
  return FittingTarget (points, normals);
}

TEST (ScanView, TheViewingAxisIsTheDirectionTheNormalsShareWhateverTheirSigns)
{
  const Eigen::Matrix3d turn = Eigen::AngleAxisd (0.7, Eigen::Vector3d (1.0, 2.0, 0.5).normalized ()).toRotationMatrix ();
  const FittingTarget scan = turnedHeightField (turn);
  const Eigen::Vector3d axis = fitting_detail::viewingAxis (scan, Eigen::Vector3d::UnitX ());
  // The wave tilts normals by up to 28 degrees around z; their scatter's principal axis is z within a degree.
  EXPECT_GT (std::abs (axis.dot (turn.col (2))), std::cos (1.0 * M_PI / 180.0));
  // Without normals: the fallback.
  const FittingTarget bare (scan.points ());
  EXPECT_NEAR (fitting_detail::viewingAxis (bare, Eigen::Vector3d (0.0, 3.0, 0.0)).y (), 1.0, 1e-12);
}

TEST (ScanView, ADepthBufferMeasuresHowFarTheFrontmostPointLiesInFront)
{
  // Two layers seen along +z: a plane at z = 0 and a "hand" at z = 30 over x in [0, 20]; 2 mm cells.
  Eigen::Matrix3Xd points (3, 0);
  std::vector<Eigen::Vector3d> list;
  for (double x = -20.0; x <= 20.0; x += 0.5)
    for (double y = -20.0; y <= 20.0; y += 0.5) {
      list.emplace_back (x, y, 0.0);
      if (x >= 0.0)
        list.emplace_back (x, y, 30.0);
    }
  points.resize (3, static_cast<Eigen::Index> (list.size ()));
  for (std::size_t i = 0; i < list.size (); ++i)
    points.col (static_cast<Eigen::Index> (i)) = list[i];
  const DepthBuffer seen (points, Eigen::Vector3d (0.0, 0.0, 2.0), 2.0);
  EXPECT_NEAR (seen.inFront (Eigen::Vector3d (-10.0, 5.0, -4.0)), 4.0, 1e-12);   // 4 mm behind the plane
  EXPECT_NEAR (seen.inFront (Eigen::Vector3d (10.0, 5.0, -4.0)), 34.0, 1e-12);   // behind the hand
  EXPECT_NEAR (seen.inFront (Eigen::Vector3d (-10.0, 5.0, 6.0)), -6.0, 1e-12);   // floating in front of the plane
  EXPECT_TRUE (std::isnan (seen.inFront (Eigen::Vector3d (50.0, 0.0, 0.0))));     // beside the points: no cell
  EXPECT_FALSE (seen.inFront (Eigen::Vector3d (50.0, 0.0, 0.0)) > 0.0);
  EXPECT_EQ (seen.cell (), 2.0);
  EXPECT_EQ (seen.cellCount (), 21u * 21u);  // 40 mm across in 2 mm cells
  // Seen from the other side the plane is in front of the hand.
  const DepthBuffer behind (points, Eigen::Vector3d (0.0, 0.0, -1.0), 2.0);
  EXPECT_NEAR (behind.inFront (Eigen::Vector3d (10.0, 5.0, 40.0)), 40.0, 1e-12);
}

TEST (ScanView, ADepthBufferOfAHugeSceneKeepsItsCellsBounded)
{
  // Two points 100 m apart (a room scan in mm): 2 mm cells would be 2.5e9; the cells grow instead.
  Eigen::Matrix3Xd points (3, 3);
  points << 0.0, 1e5, 5e4, 0.0, 1e5, 5e4, 0.0, 0.0, 10.0;
  const DepthBuffer seen (points, Eigen::Vector3d::UnitZ (), 2.0);
  EXPECT_LE (seen.cellCount (), 4'000'000u);
  EXPECT_GT (seen.cell (), 40.0);
  EXPECT_NEAR (seen.inFront (Eigen::Vector3d (5e4, 5e4, 4.0)), 6.0, 1e-9);
}

} // namespace
