#pragma once
// What the viewer shows, in plain types (no VTK): meshes, per-vertex distances, landmarks and captions, and
// how the pieces are put together from files. render.h turns a Scene into pixels.

#include "palette.h"

#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/common/mesh.h>

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace mlwave {

class LandmarkMapping;
class MultilinearWaveletModel;

namespace view {

/** \brief An axis-aligned box in mm; empty until something is added. */
struct Bounds
{
  Eigen::Vector3d min = Eigen::Vector3d::Constant (0.0);
  Eigen::Vector3d max = Eigen::Vector3d::Constant (-1.0);

  bool empty () const { return (max.array () < min.array ()).any (); }
  Eigen::Vector3d centre () const { return 0.5 * (min + max); }
  /** \brief Half the diagonal: the radius of the sphere around the box. */
  double radius () const { return empty () ? 0.0 : 0.5 * (max - min).norm (); }
  void add (const Eigen::Vector3d& point);
};

/** \brief A plot under the view (sequences): values per frame, each series scaled to its own largest value, the
  * current frame marked. */
struct ScenePlot
{
  struct Series
  {
    std::string name;            ///< "residual rms (mm)"
    std::vector<double> values;  ///< one per frame; NaN: none (a gap)
    Rgb colour {255, 255, 255};
  };
  std::vector<Series> series;
  int marker = -1;  ///< the current frame's index, or -1

  bool empty () const { return series.empty (); }
};

/** \brief Everything one frame of the viewer shows. */
struct Scene
{
  /** \brief The data: a scan (a surface, or points when it has no faces), or the ground truth without a scan. */
  Mesh scan;
  /** \brief The fitted or synthesised face. */
  Mesh fit;
  /** \brief One value per fit vertex in mm, drawn through the colour map; empty: the fit in one plain colour. */
  Eigen::VectorXd fit_scalars;
  /** \brief What fit_scalars measure, for the caption ("distance to the scan"). */
  std::string scalar_name;
  LandmarkSet data_landmarks;
  LandmarkSet fit_landmarks;
  /** \brief (data landmark, fit landmark) index pairs joined by a line. */
  std::vector<std::pair<std::size_t, std::size_t>> landmark_pairs;
  /** \brief Text lines in the top left corner. */
  std::vector<std::string> caption;
  /** \brief The fit vertices the histogram under the view counts (measuredVertices); empty: every drawn one. */
  std::vector<int> histogram_vertices;
  /** \brief Drawn under the view when not empty (shown with the caption). */
  ScenePlot plot;

  bool hasScan () const { return scan.numVertices () > 0; }
  bool hasFit () const { return fit.numVertices () > 0; }
};

/** \brief The vertices that are drawn: those of some face, or every unmasked vertex of a point cloud. */
std::vector<int>
drawnVertices (const Mesh& mesh);

/** \brief The distance in mm from every column of \a points to \a data: to its surface (exact point-to-triangle,
  * TriangleMeshSearch, on \a threads threads, 0: all cores) when it has faces, to its nearest unmasked vertex when it
  * is a point cloud. Throws InvalidInputError when \a data has no vertices to measure to. */
Eigen::VectorXd
distancesToData (const Eigen::Matrix3Xd& points, const Mesh& data, unsigned threads = 0);

/** \brief \a distances of the \a drawn vertices summarised for a caption: "median 0.63 mm, 95th percentile 4.1 mm";
  * NaN distances (filled vertices) are left out. */
std::string
summariseDistances (const Eigen::VectorXd& distances, const std::vector<int>& drawn);

/** \brief The drawn vertices of \a mesh that carry data: drawnVertices without those its mask flags (the filled
  * vertices of a fitted mesh), the vertices mlw_fit's scan_distance is over. */
std::vector<int>
measuredVertices (const Mesh& mesh);

/** \brief The caption lines of a fit's distances: over \a vertices, median, 95th percentile and the share beyond
  * \a tau_mm, then the same over \a detail_region when it is not empty (template vertices of the characteristic
  * detail region), e.g. "face (19506 vertices): median 0.36 mm, 95th percentile 2.9 mm, 0.4 % beyond 10 mm". */
std::vector<std::string>
regionSummary (const Eigen::VectorXd& distances, const std::vector<int>& vertices, const std::vector<int>& detail_region,
               double tau_mm);

/** \brief The shares (summing to 1) of the finite \a distances of \a vertices in \a bins equal bins over [low, high);
  * the last bin also holds everything from high on, the first everything below low. All zero without a value. */
std::vector<double>
distanceHistogram (const Eigen::VectorXd& distances, const std::vector<int>& vertices, double low, double high, int bins);

/** \brief Index pairs of landmarks with the same name; when none share a name and \a data_names_to_fit is given,
  * data names are first translated through it (e.g. Bosphorus labels to template names). */
std::vector<std::pair<std::size_t, std::size_t>>
landmarkPairs (const LandmarkSet& data, const LandmarkSet& fit, const LandmarkMapping* data_names_to_fit = nullptr);

/** \brief The box the camera frames: the drawn vertices of the fit when there is one (a fit has no outliers),
  * else the 1st to 99th percentile box of the scan grown by 2 % of its size per side, so that a few stray scan
  * points do not shrink the face to a dot. Empty for an empty scene. */
Bounds
viewBounds (const Scene& scene);

/** \brief The files of a static scene; empty strings are absent. */
struct SceneFiles
{
  std::string scan;
  std::string fit;
  std::string ground_truth;
  std::string landmarks;      ///< data landmarks (.lm3, .bnd, .txt)
  std::string fit_landmarks;  ///< model landmarks of the fit
  std::string landmark_map;   ///< optional table from data landmark names to fit landmark names (YAML)
  unsigned threads = 0;       ///< threads of the fit's distances to a surface (0: all cores)
  double tau_mm = 10.0;       ///< the caption's "beyond tau" (mlw_fit's max_correspondence_distance)
};

/** \brief Loads a static scene: the fit coloured by its distance to the ground truth when there is one, else to
  * the scan; vertices its mask flags (filled, no data) get NaN and are drawn grey and left out of the caption, which
  * summarises the face and, for a fit on \a model's grid, its characteristic detail region (regionSummary). A fit on
  * \a model's grid without a mask of its own (OBJ) gets the template's. Without fit landmarks, a fit on \a model's grid (same vertex count) gets the template's landmarks.
  * Throws FileError for an unreadable file and InvalidInputError for files that do not go together (a ground
  * truth without a fit, nothing to show). */
Scene
loadScene (const SceneFiles& files, const MultilinearWaveletModel* model = nullptr);

} // namespace view
} // namespace mlwave
} // namespace pcl
