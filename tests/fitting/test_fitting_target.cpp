#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/fitting/unit_check.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace {

using namespace pcl::mlwave;

Eigen::Matrix3Xd
randomCloud (int n, unsigned seed)
{
  std::mt19937 rng (seed);
  std::uniform_real_distribution<double> u (-50.0, 50.0);
  Eigen::Matrix3Xd points (3, n);
  for (int i = 0; i < n; ++i)
    points.col (i) << u (rng), u (rng), u (rng);
  return points;
}

TEST (FittingTarget, NearestNeighboursMatchABruteForceSearch)
{
  const Eigen::Matrix3Xd points = randomCloud (2000, 1);
  const FittingTarget target (points);
  const Eigen::Matrix3Xd queries = randomCloud (300, 2);
  const std::vector<NearestTargetPoint> nearest = target.nearest (queries, 2);
  for (Eigen::Index q = 0; q < queries.cols (); ++q) {
    Eigen::Index best = 0;
    const double squared = (points.colwise () - queries.col (q)).colwise ().squaredNorm ().minCoeff (&best);
    EXPECT_EQ (nearest[static_cast<std::size_t> (q)].index, best);
    EXPECT_DOUBLE_EQ (nearest[static_cast<std::size_t> (q)].squared_distance, squared);
  }
  // The kd-tree survives a move of the target (it reads the points through a pointer).
  FittingTarget moved (std::move (const_cast<FittingTarget&> (target)));
  EXPECT_EQ (moved.nearest (Eigen::Vector3d (queries.col (0))).index, nearest[0].index);
  const std::vector<NearestTargetPoint> five = moved.nearestK (Eigen::Vector3d (queries.col (0)), 5);
  ASSERT_EQ (five.size (), 5u);
  for (std::size_t i = 1; i < five.size (); ++i)
    EXPECT_LE (five[i - 1].squared_distance, five[i].squared_distance);
}

TEST (FittingTarget, BoundedSearchFindsTheSameNeighboursWithinTheBoundAndSkipsFlaggedQueries)
{
  const Eigen::Matrix3Xd points = randomCloud (2000, 3);
  const FittingTarget target (points);
  Eigen::Matrix3Xd queries = randomCloud (400, 4);
  queries.rightCols (100).array () += 80.0;  // a quarter far outside the cloud
  std::vector<std::uint8_t> skip (400, 0);
  for (std::size_t q = 0; q < skip.size (); q += 7)
    skip[q] = 1;
  const double bound = 6.0;
  const std::vector<NearestTargetPoint> all = target.nearest (queries, 2);
  const std::vector<NearestTargetPoint> within = target.nearest (queries, 2, skip, bound);
  int inside = 0, beyond = 0;
  for (std::size_t q = 0; q < all.size (); ++q) {
    if (skip[q] || all[q].squared_distance > bound * bound) {
      EXPECT_EQ (within[q].index, -1) << q;
      EXPECT_TRUE (std::isinf (within[q].squared_distance)) << q;
      beyond += skip[q] ? 0 : 1;
      continue;
    }
    ++inside;
    EXPECT_EQ (within[q].index, all[q].index) << q;
    EXPECT_EQ (within[q].squared_distance, all[q].squared_distance) << q;
  }
  EXPECT_GT (inside, 100);
  EXPECT_GT (beyond, 80);
  // No bound: every query not skipped gets its nearest point, exactly as the plain search.
  const std::vector<NearestTargetPoint> unbounded = target.nearest (queries, 1, skip);
  for (std::size_t q = 0; q < all.size (); ++q)
    EXPECT_EQ (unbounded[q].index, skip[q] ? -1 : all[q].index) << q;
  EXPECT_THROW (target.nearest (queries, 1, std::vector<std::uint8_t> (3, 0)), InvalidInputError);
}

TEST (FittingTarget, HintsBoundTheSearchWithoutChangingItsAnswer)
{
  // An integer lattice: queries at cell centres are equally far from 8 points, so the tie-break is tested too.
  Eigen::Matrix3Xd points (3, 10 * 10 * 10);
  for (int i = 0; i < 1000; ++i)
    points.col (i) << i % 10, (i / 10) % 10, i / 100;
  const FittingTarget target (points);
  Eigen::Matrix3Xd queries = 0.09 * randomCloud (300, 5).array () + 4.5;  // within 4.5 of the lattice's centre
  for (Eigen::Index q = 0; q < 60; ++q)
    queries.col (q) = queries.col (q).array ().floor () + 0.5;  // cell centres
  queries.rightCols (40).array () += 20.0;                      // far outside the lattice
  std::vector<std::uint8_t> skip (300, 0);
  skip[7] = skip[100] = 1;
  std::mt19937 rng (6);
  std::uniform_int_distribution<int> any (-1, 999);
  const std::vector<NearestTargetPoint> previous = target.nearest (Eigen::Matrix3Xd (queries.array () + 0.3), 1);
  for (const double bound : {std::numeric_limits<double>::infinity (), 2.0}) {
    const std::vector<NearestTargetPoint> plain = target.nearest (queries, 2, skip, bound);
    std::vector<int> near_hints, random_hints;
    for (const NearestTargetPoint& p : previous)
      near_hints.push_back (p.index);  // where the queries were before they moved
    for (int q = 0; q < 300; ++q)
      random_hints.push_back (any (rng));  // any point bounds the distance, however far
    for (const std::vector<int>* hints : {&near_hints, &random_hints}) {
      const std::vector<NearestTargetPoint> hinted = target.nearest (queries, 2, skip, bound, *hints);
      for (std::size_t q = 0; q < plain.size (); ++q) {
        EXPECT_EQ (hinted[q].index, plain[q].index) << q << " bound " << bound;
        EXPECT_EQ (hinted[q].squared_distance, plain[q].squared_distance) << q << " bound " << bound;
      }
    }
  }
  // A skipped query stays unsearched whatever its hint.
  const std::vector<NearestTargetPoint> skipped = target.nearest (queries, 1, skip, 2.0, std::vector<int> (300, 0));
  EXPECT_EQ (skipped[7].index, -1);
  EXPECT_EQ (skipped[100].index, -1);
  EXPECT_THROW (target.nearest (queries, 1, skip, 1.0, std::vector<int> (3, 0)), InvalidInputError);
}

/** A tilted plane z = 0.5 x - 0.25 y sampled on a grid, as a mesh of quads or as a cloud. */
Mesh
tiltedPlane (bool with_faces)
{
  Mesh mesh;
  const int n = 20;
  mesh.vertices.resize (3, n * n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      mesh.vertices.col (r * n + c) << c * 2.0, r * 2.0, 0.5 * c * 2.0 - 0.25 * r * 2.0;
  if (with_faces)
    for (int r = 0; r + 1 < n; ++r)
      for (int c = 0; c + 1 < n; ++c)
        mesh.faces.add ({r * n + c, r * n + c + 1, (r + 1) * n + c + 1, (r + 1) * n + c});
  return mesh;
}

TEST (FittingTarget, MeshesGetAreaWeightedNormalsAndCloudsEstimatedOnes)
{
  const Eigen::Vector3d expected = Eigen::Vector3d (-0.5, 0.25, 1.0).normalized ();
  for (bool faces : {true, false}) {
    const FittingTarget target = FittingTarget::fromMesh (tiltedPlane (faces));
    ASSERT_EQ (target.normals ().cols (), 400);
    for (Eigen::Index i = 0; i < 400; ++i) {
      ASSERT_TRUE (target.hasNormal (i));
      EXPECT_NEAR (std::abs (target.normals ().col (i).dot (expected)), 1.0, 1e-9) << (faces ? "mesh " : "cloud ") << i;
    }
  }
}

TEST (FittingTarget, CollinearNeighbourhoodsAndMaskedPointsGetNoNormal)
{
  Mesh line;
  line.vertices.resize (3, 30);
  for (int i = 0; i < 30; ++i)
    line.vertices.col (i) << i, 2.0 * i, 0.0;
  const FittingTarget target = FittingTarget::fromMesh (line);
  for (Eigen::Index i = 0; i < target.size (); ++i)
    EXPECT_FALSE (target.hasNormal (i));

  Mesh plane = tiltedPlane (true);
  plane.mask.assign (400, 0);
  plane.mask[7] = 1;
  plane.vertices (0, 9) = std::numeric_limits<double>::quiet_NaN ();
  EXPECT_EQ (FittingTarget::fromMesh (plane).size (), 398);
}

TEST (UnitCheck, CentimetreAndMetreScansAreRecognisedFromTheLandmarkSpread)
{
  LandmarkSet model, data_mm, data_cm, data_m;
  const Eigen::Matrix3Xd points = randomCloud (6, 3);
  for (int i = 0; i < 6; ++i) {
    const std::string name = "p" + std::to_string (i);
    model.add (name, points.col (i));
    data_mm.add (name, 1.2 * points.col (i) + Eigen::Vector3d (100, 0, 0));
    data_cm.add (name, 0.1 * points.col (i));
    data_m.add (name, 0.001 * points.col (i));
  }
  EXPECT_FALSE (checkLandmarkUnits (model, data_mm).likely_unit);
  EXPECT_NEAR (checkLandmarkUnits (model, data_mm).spread_ratio, 1.2, 1e-12);
  EXPECT_EQ (checkLandmarkUnits (model, data_cm).likely_unit, LengthUnit::Centimetre);
  EXPECT_EQ (checkLandmarkUnits (model, data_m).likely_unit, LengthUnit::Metre);
  EXPECT_EQ (checkLandmarkUnits (model, LandmarkSet ()).spread_ratio, 0.0);
}

} // namespace
