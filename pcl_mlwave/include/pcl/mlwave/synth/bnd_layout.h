#pragma once

#include <pcl/mlwave/common/landmark_set.h>

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief How one row of a BU .bnd file is placed on the ICT face, and the ICT vertex that results.
  *
  * A row is either \a at a template landmark (ictLandmarks ()), optionally moved \a down_mm along -y (ICT's
  * up is +y) before the nearest vertex is taken, or \a along a polyline of template landmarks at \a fraction
  * of its arc length; the point lies on the neutral face and the row gets the nearest ICT vertex to it.
  */
struct BndRowRule
{
  int row = 0;
  int vertex = -1;                    ///< the ICT vertex the table stores for this row
  std::string at;                     ///< a template landmark name, or empty
  double down_mm = 0.0;               ///< with \a at: offset along -y before the nearest vertex is taken
  std::vector<std::string> along;     ///< template landmark names of a polyline, or empty
  double fraction = 0.0;              ///< with \a along: arc-length fraction in [0, 1]
};

/** \brief The 83 rows of a BU-3DFE / BU-4DFE .bnd file as vertices of the ICT face region.
  *
  * Read from launch_configs/synth/bu3dfe_83_on_ict.yaml:
  *
  *     format: pcl_mlwave_bnd_layout
  *     version: 1
  *     nearest_among_vertices: 6706      # nearest-vertex searches stay on the narrow face
  *     rows:
  *       0: {vertex: 1528, at: multipie_39}
  *       1: {vertex: 1532, along: [multipie_39, multipie_38, multipie_37, multipie_36], fraction: 0.25}
  *       21: {vertex: 268, at: multipie_17, down_mm: 7}
  *
  * Rows are numbered 0..N-1 without gaps. The rules are kept with the vertices so that a test can re-derive
  * every vertex on the ICT neutral (resolveBndRow) and the table cannot drift from its documentation.
  */
class BndLayout
{
public:
  /** \brief Parses the YAML text; throws FileError naming \a source and the line. */
  static BndLayout parse (std::string_view text, const std::string& source);
  /** \brief Reads the YAML file at \a path. */
  static BndLayout load (const std::string& path);

  std::size_t size () const { return rows_.size (); }
  const std::vector<BndRowRule>& rows () const { return rows_; }
  /** \brief The ICT vertex of every row, in row order. */
  std::vector<int> vertices () const;
  /** \brief Vertex searches consider ICT vertices [0, nearestAmongVertices ()). */
  int nearestAmongVertices () const { return nearest_among_; }

  /** \brief The rows as landmarks "0".."N-1" on \a vertices (one column per mesh vertex): each row's vertex
    * index and that vertex's position, as a BU .bnd stores them. Throws InvalidInputError when a row's vertex
    * is outside \a vertices. */
  LandmarkSet landmarksOn (const Eigen::Matrix3Xd& vertices) const;

private:
  std::vector<BndRowRule> rows_;
  int nearest_among_ = 0;
};

/** \brief The vertex \a rule selects on \a neutral (ICT face region, mm) among vertices [0, \a searchable):
  * the landmark's own vertex for a plain \a at rule, else the nearest vertex to the rule's point. Throws
  * InvalidInputError for an unknown landmark name or a fraction outside [0, 1]. */
int
resolveBndRow (const BndRowRule& rule, const Eigen::Matrix3Xd& neutral, int searchable);

/** \brief The point \a rule describes on \a neutral (before the nearest vertex is taken). */
Eigen::Vector3d
bndRowPoint (const BndRowRule& rule, const Eigen::Matrix3Xd& neutral);

} // namespace mlwave
} // namespace pcl
