#pragma once
// Quad base meshes for the hierarchy and wavelet tests: irregular disc, open box, closed cube,
// torus. Each comes with plausible positions (rows = vertices, columns x, y, z).

#include <pcl/mlwave/common/polygon_list.h>

#include <Eigen/Core>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {
namespace test {

struct QuadMesh
{
  std::string name;
  PolygonList quads;
  Eigen::MatrixXd positions;  // one row per vertex

  int numVertices () const { return static_cast<int> (positions.rows ()); }
};

/** A disc with an interior valence-5 centre, five interior valence-3 vertices (not adjacent),
  * valence-4 interior vertices, regular boundary vertices, two boundary vertices with three
  * faces and two corners (one quad sticking out). 23 vertices, 16 quads. */
inline QuadMesh
irregularDisc ()
{
  QuadMesh mesh;
  mesh.name = "irregular_disc";
  const int n = 5;
  const double pi = 3.14159265358979323846;
  std::vector<Eigen::Vector3d> points;
  points.emplace_back (0.0, 0.0, 0.3);  // centre 0
  for (int i = 0; i < n; ++i) {  // spokes 1..5
    const double a = 2.0 * pi * i / n;
    points.emplace_back (std::cos (a), std::sin (a), 0.2);
  }
  for (int i = 0; i < n; ++i) {  // rims 6..10
    const double a = 2.0 * pi * (i + 0.5) / n;
    points.emplace_back (1.4 * std::cos (a), 1.4 * std::sin (a), 0.1);
  }
  const auto spoke = [&] (int i) { return 1 + (i % n); };
  const auto rim = [&] (int i) { return 1 + n + (i % n); };
  for (int i = 0; i < n; ++i)
    mesh.quads.add ({0, spoke (i), rim (i), spoke (i + 1)});
  // Boundary loop of the inner disc, counter-clockwise: s0 r0 s1 r1 ...
  std::vector<int> loop;
  for (int i = 0; i < n; ++i) {
    loop.push_back (spoke (i));
    loop.push_back (rim (i));
  }
  const int first_outer = static_cast<int> (points.size ());
  for (std::size_t k = 0; k < loop.size (); ++k) {
    const double a = pi * static_cast<double> (k) / n;
    points.emplace_back (2.3 * std::cos (a), 2.3 * std::sin (a), -0.1 + 0.05 * static_cast<double> (k % 3));
  }
  const int m = static_cast<int> (loop.size ());
  for (int k = 0; k < m; ++k)
    mesh.quads.add ({loop[static_cast<std::size_t> ((k + 1) % m)], loop[static_cast<std::size_t> (k)], first_outer + k,
                     first_outer + (k + 1) % m});
  // A quad sticking out of outer edge (o0, o1): o0 and o1 get three faces, p and q are corners.
  const int p = static_cast<int> (points.size ());
  points.emplace_back (3.2, -0.2, 0.0);
  points.emplace_back (2.9, 1.6, 0.2);
  mesh.quads.add ({first_outer + 1, first_outer, p, p + 1});
  mesh.positions.resize (static_cast<Eigen::Index> (points.size ()), 3);
  for (std::size_t i = 0; i < points.size (); ++i)
    mesh.positions.row (static_cast<Eigen::Index> (i)) = points[i].transpose ();
  return mesh;
}

/** The unit cube: 8 interior valence-3 vertices, each adjacent to three others. */
inline QuadMesh
cube ()
{
  QuadMesh mesh;
  mesh.name = "cube";
  mesh.positions.resize (8, 3);
  for (int v = 0; v < 8; ++v)
    mesh.positions.row (v) << (v & 1), (v >> 1) & 1, (v >> 2) & 1;
  mesh.quads.add ({0, 2, 3, 1});
  mesh.quads.add ({4, 5, 7, 6});
  mesh.quads.add ({0, 1, 5, 4});
  mesh.quads.add ({2, 6, 7, 3});
  mesh.quads.add ({0, 4, 6, 2});
  mesh.quads.add ({1, 3, 7, 5});
  return mesh;
}

/** The cube without its top: four interior valence-3 vertices forming a 4-cycle, four
  * boundary vertices. */
inline QuadMesh
openBox ()
{
  QuadMesh mesh = cube ();
  mesh.name = "open_box";
  PolygonList quads;
  for (std::size_t f = 0; f < mesh.quads.size (); ++f)
    if (f != 1)
      quads.add (mesh.quads[f].begin (), mesh.quads[f].end ());
  mesh.quads = quads;
  return mesh;
}

/** A closed torus of \a nu x \a nv quads: every vertex interior with valence 4. */
inline QuadMesh
torus (int nu = 4, int nv = 6)
{
  QuadMesh mesh;
  mesh.name = "torus";
  const double pi = 3.14159265358979323846;
  mesh.positions.resize (nu * nv, 3);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2.0 * pi * i / nu;
      const double w = 2.0 * pi * j / nv;
      mesh.positions.row (i * nv + j) << (2.0 + 0.7 * std::cos (u)) * std::cos (w), (2.0 + 0.7 * std::cos (u)) * std::sin (w),
          0.7 * std::sin (u);
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j)
      mesh.quads.add ({i * nv + j, ((i + 1) % nu) * nv + j, ((i + 1) % nu) * nv + (j + 1) % nv, i * nv + (j + 1) % nv});
  return mesh;
}

/** Uniform random numbers in [-1, 1], reproducible. */
inline Eigen::MatrixXd
randomMatrix (Eigen::Index rows, Eigen::Index cols, unsigned seed)
{
  std::mt19937 generator (seed);
  std::uniform_real_distribution<double> uniform (-1.0, 1.0);
  Eigen::MatrixXd result (rows, cols);
  for (Eigen::Index c = 0; c < cols; ++c)
    for (Eigen::Index r = 0; r < rows; ++r)
      result (r, c) = uniform (generator);
  return result;
}

/** Relative max-norm difference, the measure every round-trip test uses. */
inline double
relativeError (const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected)
{
  const double scale = std::max (expected.cwiseAbs ().maxCoeff (), 1e-300);
  return (actual - expected).cwiseAbs ().maxCoeff () / scale;
}

} // namespace test
} // namespace mlwave
} // namespace pcl
