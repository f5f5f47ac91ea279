#pragma once

#include <pcl/mlwave/common/mesh.h>
#include <pcl/mlwave/synth/seeded_random.h>

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief A pinhole range camera: image pixel (col, row) looks along rotation * ((col - cx)/f, (row - cy)/f, 1). */
struct RangeCamera
{
  Eigen::Vector3d position = Eigen::Vector3d::Zero ();
  /** Camera-to-world rotation: columns are the image right, image down and viewing directions. */
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity ();
  double focal_px = 1000.0;
  int cols = 640;
  int rows = 480;

  Eigen::Vector3d rayDirection (double col, double row) const;

  /** \brief A camera at \a distance from \a target looking along \a view_direction (from the camera towards
    * the target), with the image "up" as close to \a up as possible and a focal length chosen so that one pixel
    * spans \a pixel_pitch at the target. */
  static RangeCamera lookingAt (const Eigen::Vector3d& target, const Eigen::Vector3d& view_direction,
                                const Eigen::Vector3d& up, double distance, double pixel_pitch, int cols, int rows);
};

/** \brief A ray-cast range image, row-major (pixel index = row * cols + col), in world coordinates (mm). */
struct RangeImage
{
  int rows = 0;
  int cols = 0;
  Eigen::Matrix3Xd points;       ///< hit points; undefined where !valid
  std::vector<std::uint8_t> valid;
  std::vector<int> part;          ///< which scene surface each pixel hit (-1 none)
  Eigen::VectorXd incidence;      ///< |cos| of the angle between ray and surface normal

  std::size_t numValid () const;
  /** \brief The valid points as a cloud (no faces) and, when asked, the pixel of each point. */
  Mesh toCloud (std::vector<int>* pixel_of_point = nullptr) const;
};

/** \brief Ray casts a scene of triangle meshes (a face and its occluders) from a RangeCamera. */
class RangeScanner
{
public:
  RangeScanner ();
  ~RangeScanner ();

  /** \brief Adds a surface to the scene; \a part tags pixels that hit it (0 = the face, by convention). */
  void addSurface (const Mesh& surface, int part);
  void clear ();

  /** \brief One ray per pixel; the first surface hit wins (multi-threaded, deterministic). */
  RangeImage scan (const RangeCamera& camera) const;

  /** \brief The first surface along one ray: its part and the ray parameter t (direction normalised). */
  struct RayHit
  {
    int part = -1;
    double distance = 0.0;
    Eigen::Vector3d point = Eigen::Vector3d::Zero ();
    double incidence = 0.0;
  };
  std::optional<RayHit> castRay (const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/** \brief Acquisition artefacts of a structured-light / laser face scanner, as in Bosphorus scans. */
struct ScanNoise
{
  double depth_sigma = 0.3;               ///< mm, Gaussian noise along the ray
  double outlier_fraction = 0.002;        ///< pixels moved far along their ray
  double outlier_max_offset = 25.0;       ///< mm
  int holes = 4;                          ///< random missing blobs
  double hole_radius_px = 6.0;
  double grazing_dropout_cos = 0.26;      ///< drop pixels seen at more than ~75 degrees
  double bump_amplitude = 0.0;            ///< mm, rough bumps (facial hair) in the bump region; 0 = none
  double bump_scale_px = 2.0;
};

/** \brief Applies \a noise to the pixels of \a image whose part is in \a noisy_parts (default: the face, 0).
  * \a bump_region, if not empty, flags per pixel where facial-hair bumps go. Deterministic for a given \a random. */
void
applyScanNoise (RangeImage& image, const RangeCamera& camera, const ScanNoise& noise, SeededRandom& random,
                const std::vector<std::uint8_t>& bump_region = {});

} // namespace mlwave
} // namespace pcl
