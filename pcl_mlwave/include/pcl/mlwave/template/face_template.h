#pragma once

#include <pcl/mlwave/template/grid_size.h>
#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/common/mesh.h>
#include <pcl/mlwave/template/occlusion.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief A named landmark of the face template: a fixed sparse combination of grid vertices,
  * position = sum_i weights[i].weight * x(weights[i].vertex), the same for every shape on the grid. */
struct GridLandmark
{
  std::string name;
  std::vector<GridWeight> weights;

  bool operator== (const GridLandmark& other) const { return name == other.name && weights == other.weights; }
};

/** \brief A named set of grid vertices (strictly ascending indices), e.g. an evaluation mask. */
struct GridRegion
{
  std::string name;
  std::vector<int> vertices;

  bool operator== (const GridRegion& other) const { return name == other.name && vertices == other.vertices; }
};

/** \brief The face template on the regular wavelet grid.
  *
  * Holds what every later stage shares: the grid size (row-major vertex order), the per-vertex mask
  * (nonzero: the vertex carries no data, it is filled), the neutral (mean) geometry of every grid vertex,
  * named landmarks as sparse combinations of grid vertices, and named regions: the characteristic detail
  * region (paper Fig. 3) and the vertices that stay unoccluded under each occlusion type (paper Fig. 6).
  * Output meshes use the grid quads whose four corners are unmasked.
  */
class FaceTemplate
{
public:
  using Ptr = std::shared_ptr<FaceTemplate>;
  using ConstPtr = std::shared_ptr<const FaceTemplate>;
  using SparseRowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

  /** Region names used by the builders. */
  static constexpr const char* kCharacteristicDetailRegion = "characteristic_detail";

  /** \brief The name of the region that stays unoccluded under \a occlusion ("unoccluded_eye", ...). */
  static std::string
  unoccludedRegionName (Occlusion occlusion);

  /** \brief An empty template (no grid). */
  FaceTemplate () = default;

  /** \brief A template without landmarks or regions; throws InvalidInputError when the sizes disagree,
    * the geometry holds NaN or Inf, or a mask entry is other than 0 or 1. */
  FaceTemplate (const GridSize& grid, const Eigen::Matrix3Xd& neutral, const std::vector<std::uint8_t>& mask);

  const GridSize& grid () const { return grid_; }
  Eigen::Index numVertices () const { return neutral_.cols (); }
  /** \brief The neutral (mean) geometry, 3 x grid vertices, masked vertices filled. */
  const Eigen::Matrix3Xd& neutral () const { return neutral_; }
  /** \brief One flag per grid vertex: 1 where the vertex carries no data. */
  const std::vector<std::uint8_t>& mask () const { return mask_; }
  bool isMasked (Eigen::Index g) const { return mask_[g] != 0; }
  Eigen::Index numUnmasked () const;

  /** \brief The grid quads whose corners are all unmasked (counter-clockwise seen from the front). */
  PolygonList faces () const;
  /** \brief \a geometry (3 x grid vertices) with faces() and the mask. */
  Mesh mesh (const Eigen::Matrix3Xd& geometry) const;
  Mesh neutralMesh () const { return mesh (neutral_); }

  /** \brief Adds a landmark; throws InvalidInputError for a taken or empty name, no weights, a vertex out
    * of range or a non-finite weight. */
  void addLandmark (const std::string& name, const std::vector<GridWeight>& weights);
  const std::vector<GridLandmark>& landmarks () const { return landmarks_; }
  /** \brief The landmark called \a name, or nullptr. */
  const GridLandmark* findLandmark (const std::string& name) const;
  std::vector<std::string> landmarkNames () const;

  /** \brief The position of \a landmark on \a geometry (3 x grid vertices). */
  Eigen::Vector3d landmarkPosition (const GridLandmark& landmark, const Eigen::Matrix3Xd& geometry) const;
  /** \brief The position of the landmark called \a name; throws InvalidInputError if there is none. */
  Eigen::Vector3d landmarkPosition (const std::string& name, const Eigen::Matrix3Xd& geometry) const;
  /** \brief Every landmark on \a geometry, named, in template order, in mm. */
  LandmarkSet landmarkPositions (const Eigen::Matrix3Xd& geometry) const;
  /** \brief The landmarks as one sparse operator: landmarks x grid vertices. */
  SparseRowMatrix landmarkOperator () const;

  /** \brief Adds or replaces a region; \a vertices are sorted and deduplicated; throws InvalidInputError
    * for an empty name or a vertex out of range. */
  void setRegion (const std::string& name, std::vector<int> vertices);
  const std::vector<GridRegion>& regions () const { return regions_; }
  /** \brief The region called \a name, or nullptr. */
  const GridRegion* findRegion (const std::string& name) const;
  /** \brief One flag per grid vertex, 1 inside the region called \a name; throws InvalidInputError if there is none. */
  std::vector<std::uint8_t> regionMask (const std::string& name) const;

  bool operator== (const FaceTemplate& other) const;
  bool operator!= (const FaceTemplate& other) const { return !(*this == other); }

private:
  GridSize grid_ {0, 0};
  Eigen::Matrix3Xd neutral_;
  std::vector<std::uint8_t> mask_;
  std::vector<GridLandmark> landmarks_;
  std::vector<GridRegion> regions_;
};

} // namespace mlwave
} // namespace pcl
