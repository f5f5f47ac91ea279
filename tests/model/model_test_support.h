#pragma once
// Small domains and synthetic databases for the model tests, and byte helpers for the model file tests.

#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>

#include <Eigen/Core>

#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace pcl {
namespace mlwave {
namespace test {

/** A base grid refined \a levels times, and a flat template on it (spacing 10) with \a masked vertices masked. */
struct SmallDomain
{
  SubdivisionHierarchy::ConstPtr hierarchy;
  FaceTemplate::ConstPtr face_template;

  explicit SmallDomain (int base_rows = 3, int base_cols = 4, int levels = 2, std::vector<int> masked = {})
  {
    hierarchy = SubdivisionHierarchyFactory::regularGrid (base_rows, base_cols, levels);
    const GridSize grid {(base_rows - 1) * (1 << levels) + 1, (base_cols - 1) * (1 << levels) + 1};
    Eigen::Matrix3Xd neutral (3, grid.numVertices ());
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c)
        neutral.col (grid.index (r, c)) << c * 10.0, -r * 10.0, 0.0;
    std::vector<std::uint8_t> mask (static_cast<std::size_t> (grid.numVertices ()), 0);
    for (int g : masked)
      mask[static_cast<std::size_t> (g)] = 1;
    auto face = std::make_shared<FaceTemplate> (grid, neutral, mask);
    face->addLandmark ("centre", {{static_cast<int> (grid.numVertices () / 2), 1.0}});
    face->setRegion ("characteristic_detail", {0, 1, 2});
    face_template = face;
  }

  Eigen::Index vertices () const { return face_template->numVertices (); }
};

/** Shapes with a smooth identity part and a smooth expression part that interact (trainer layout), of full
  * multilinear rank. */
inline Eigen::MatrixXd
syntheticShapes (const FaceTemplate& face_template, int identities, int expressions, unsigned seed)
{
  std::mt19937 rng (seed);
  std::normal_distribution<double> normal;
  const Eigen::Index n = face_template.numVertices ();
  Eigen::MatrixXd shapes (n, 3 * identities * expressions);
  std::vector<Eigen::Vector3d> id (static_cast<std::size_t> (identities)), ex (static_cast<std::size_t> (expressions));
  for (auto& v : id) v = Eigen::Vector3d (normal (rng), normal (rng), normal (rng));
  for (auto& v : ex) v = Eigen::Vector3d (normal (rng), normal (rng), normal (rng));
  Eigen::MatrixXd noise (n, 3 * identities * expressions);
  for (Eigen::Index k = 0; k < noise.size (); ++k)
    noise.data ()[k] = 0.05 * normal (rng);
  for (int i = 0; i < identities; ++i)
    for (int e = 0; e < expressions; ++e)
      for (Eigen::Index g = 0; g < n; ++g) {
        const Eigen::Vector3d p = face_template.neutral ().col (g);
        const double u = p.x () / 120.0, v = -p.y () / 80.0;
        const Eigen::Vector3d shape =
          p + Eigen::Vector3d (0, 0, 5.0 * std::sin (3 * u + id[i].x ()) * (1 + 0.2 * ex[e].y ())) +
          Eigen::Vector3d (ex[e].x () * v, id[i].y () * u * v, ex[e].z () * id[i].z () * u);
        shapes.block<1, 3> (g, 3 * (i * expressions + e)) = shape.transpose ();
      }
  return shapes + noise;
}

/** Shapes of exact low multilinear rank: s(i, e) = m + B ([1; a_i] (x) [1; b_e]) with a_i and b_e random
  * vectors of \a rank entries and B random: affine in each code, so the centred data has rank <= rank + 1
  * in each mode, and any identity code is an affine combination of rank + 1 others. */
inline Eigen::MatrixXd
lowRankShapes (const FaceTemplate& face_template, int identities, int expressions, int rank, unsigned seed)
{
  std::mt19937 rng (seed);
  std::normal_distribution<double> normal;
  const Eigen::Index n = face_template.numVertices ();
  const int k = rank + 1;
  Eigen::MatrixXd basis (3 * n, k * k);
  for (Eigen::Index j = 0; j < basis.size (); ++j)
    basis.data ()[j] = normal (rng);
  Eigen::MatrixXd a = Eigen::MatrixXd::Ones (k, identities), b = Eigen::MatrixXd::Ones (k, expressions);
  for (int i = 0; i < identities; ++i)
    for (int r = 1; r < k; ++r)
      a (r, i) = normal (rng);
  for (int e = 0; e < expressions; ++e)
    for (int r = 1; r < k; ++r)
      b (r, e) = normal (rng);
  Eigen::MatrixXd shapes (n, 3 * identities * expressions);
  for (int i = 0; i < identities; ++i)
    for (int e = 0; e < expressions; ++e) {
      Eigen::VectorXd product (k * k);
      Eigen::Map<Eigen::MatrixXd> (product.data (), k, k) = b.col (e) * a.col (i).transpose ();
      const Eigen::VectorXd flat = basis * product;  // vertex-interleaved
      const Eigen::Map<const Eigen::Matrix3Xd> shape (flat.data (), 3, n);
      shapes.middleCols (3 * (i * expressions + e), 3) = (shape + face_template.neutral ()).transpose ();
    }
  return shapes;
}

/** The trainer layout of a database as the d1 x (identities * expressions) matrix MultilinearModel::train
  * takes, vertex-interleaved. */
inline Eigen::MatrixXd
interleaved (const Eigen::MatrixXd& grid_shapes)
{
  const Eigen::Index n = grid_shapes.rows (), samples = grid_shapes.cols () / 3;
  Eigen::MatrixXd data (3 * n, samples);
  for (Eigen::Index s = 0; s < samples; ++s) {
    const Eigen::Matrix3Xd shape = grid_shapes.middleCols (3 * s, 3).transpose ();
    data.col (s) = Eigen::Map<const Eigen::VectorXd> (shape.data (), 3 * n);
  }
  return data;
}

/** zlib's CRC-32, computed independently. */
inline std::uint32_t
crc32 (std::string_view bytes)
{
  std::uint32_t crc = 0xffffffffu;
  for (unsigned char byte : bytes) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k)
      crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

/** \a blob with its payload size and trailing checksum recomputed, to reach the checks behind the checksum. */
inline std::string
resealed (std::string blob)
{
  const std::uint64_t payload = blob.size () - 28;
  std::memcpy (&blob[16], &payload, 8);  // the test machines are little-endian
  const std::uint32_t crc = crc32 (std::string_view (blob).substr (0, blob.size () - 4));
  std::memcpy (&blob[blob.size () - 4], &crc, 4);
  return blob;
}

template <typename T> void
poke (std::string& blob, std::size_t offset, T value)
{
  std::memcpy (&blob[offset], &value, sizeof (T));
}

template <typename T> T
peek (const std::string& blob, std::size_t offset)
{
  T value;
  std::memcpy (&value, &blob[offset], sizeof (T));
  return value;
}

} // namespace test
} // namespace mlwave
} // namespace pcl
