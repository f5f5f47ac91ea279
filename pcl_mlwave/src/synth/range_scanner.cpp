#include "../parallel_for.h"
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/range_scanner.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <Eigen/Geometry>

#include <algorithm>

namespace pcl {
namespace mlwave {

Eigen::Vector3d
RangeCamera::rayDirection (double col, double row) const
{
  const double cx = 0.5 * (cols - 1), cy = 0.5 * (rows - 1);
  return (rotation * Eigen::Vector3d ((col - cx) / focal_px, (row - cy) / focal_px, 1.0)).normalized ();
}

RangeCamera
RangeCamera::lookingAt (const Eigen::Vector3d& target, const Eigen::Vector3d& view_direction, const Eigen::Vector3d& up,
                        double distance, double pixel_pitch, int cols, int rows)
{
  if (!(distance > 0.0) || !(pixel_pitch > 0.0) || cols < 1 || rows < 1)
    throw InvalidInputError ("range camera needs a positive distance, pixel pitch and image size");
  const Eigen::Vector3d forward = view_direction.normalized ();
  Eigen::Vector3d down = -(up - up.dot (forward) * forward);
  if (down.norm () < 1e-9)
    throw InvalidInputError ("range camera 'up' is parallel to the view direction");
  down.normalize ();
  RangeCamera camera;
  camera.rotation.col (0) = down.cross (forward);
  camera.rotation.col (1) = down;
  camera.rotation.col (2) = forward;
  camera.position = target - distance * forward;
  camera.focal_px = distance / pixel_pitch;
  camera.cols = cols;
  camera.rows = rows;
  return camera;
}

std::size_t
RangeImage::numValid () const
{
  return static_cast<std::size_t> (std::count (valid.begin (), valid.end (), std::uint8_t (1)));
}

Mesh
RangeImage::toCloud (std::vector<int>* pixel_of_point) const
{
  Mesh cloud;
  cloud.vertices.resize (3, static_cast<Eigen::Index> (numValid ()));
  if (pixel_of_point)
    pixel_of_point->clear ();
  Eigen::Index k = 0;
  for (std::size_t p = 0; p < valid.size (); ++p)
    if (valid[p]) {
      cloud.vertices.col (k++) = points.col (static_cast<Eigen::Index> (p));
      if (pixel_of_point)
        pixel_of_point->push_back (static_cast<int> (p));
    }
  return cloud;
}

struct RangeScanner::Impl
{
  std::vector<std::unique_ptr<TriangleMeshSearch>> surfaces;
  std::vector<Mesh> meshes;
  std::vector<int> parts;
};

RangeScanner::RangeScanner () : impl_ (std::make_unique<Impl> ()) {}
RangeScanner::~RangeScanner () = default;

void
RangeScanner::addSurface (const Mesh& surface, int part)
{
  impl_->surfaces.push_back (std::make_unique<TriangleMeshSearch> (surface));
  impl_->meshes.push_back (surface);
  impl_->parts.push_back (part);
}

void
RangeScanner::clear ()
{
  impl_->surfaces.clear ();
  impl_->meshes.clear ();
  impl_->parts.clear ();
}

std::optional<RangeScanner::RayHit>
RangeScanner::castRay (const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const
{
  const Eigen::Vector3d unit = direction.normalized ();
  std::optional<RayHit> best;
  for (std::size_t s = 0; s < impl_->surfaces.size (); ++s) {
    const auto hit = impl_->surfaces[s]->firstHit (origin, unit);
    if (!hit || !(hit->distance > 0.0) || (best && hit->distance >= best->distance))
      continue;
    RayHit result;
    result.part = impl_->parts[s];
    result.distance = hit->distance;
    result.point = hit->point;
    const Eigen::Matrix3Xd& v = impl_->meshes[s].vertices;
    const Eigen::Vector3d normal =
      (v.col (hit->corners[1]) - v.col (hit->corners[0])).cross (v.col (hit->corners[2]) - v.col (hit->corners[0]));
    result.incidence = normal.norm () > 0.0 ? std::abs (normal.normalized ().dot (unit)) : 0.0;
    best = result;
  }
  return best;
}

RangeImage
RangeScanner::scan (const RangeCamera& camera) const
{
  RangeImage image;
  image.rows = camera.rows;
  image.cols = camera.cols;
  const std::size_t pixels = static_cast<std::size_t> (camera.rows) * static_cast<std::size_t> (camera.cols);
  image.points = Eigen::Matrix3Xd::Zero (3, static_cast<Eigen::Index> (pixels));
  image.valid.assign (pixels, 0);
  image.part.assign (pixels, -1);
  image.incidence = Eigen::VectorXd::Zero (static_cast<Eigen::Index> (pixels));
  // Each pixel's ray is independent and writes only its own pixel: the image does not depend on the threads.
  detail::parallelFor (pixels, 0, [&] (std::size_t p) {
    const int row = static_cast<int> (p / static_cast<std::size_t> (camera.cols));
    const int col = static_cast<int> (p % static_cast<std::size_t> (camera.cols));
    const auto hit = castRay (camera.position, camera.rayDirection (col, row));
    if (!hit)
      return;
    const Eigen::Index index = static_cast<Eigen::Index> (p);
    image.points.col (index) = hit->point;
    image.valid[p] = 1;
    image.part[p] = hit->part;
    image.incidence[index] = hit->incidence;
  });
  return image;
}

void
applyScanNoise (RangeImage& image, const RangeCamera& camera, const ScanNoise& noise, SeededRandom& random,
                const std::vector<std::uint8_t>& bump_region)
{
  const std::size_t pixels = image.valid.size ();
  // Grazing angles first: a scanner sees too little light there.
  for (std::size_t p = 0; p < pixels; ++p)
    if (image.valid[p] && image.incidence[static_cast<Eigen::Index> (p)] < noise.grazing_dropout_cos)
      image.valid[p] = 0;
  // Holes: discs of missing pixels at random valid places (specularities, eyebrows, ...).
  std::vector<std::size_t> valid_pixels;
  for (std::size_t p = 0; p < pixels; ++p)
    if (image.valid[p] && image.part[p] == 0)
      valid_pixels.push_back (p);
  for (int h = 0; h < noise.holes && !valid_pixels.empty (); ++h) {
    const std::size_t centre = valid_pixels[static_cast<std::size_t> (random.uniform () * valid_pixels.size ()) % valid_pixels.size ()];
    const double radius = noise.hole_radius_px * random.uniform (0.5, 1.5);
    const int cr = static_cast<int> (centre / static_cast<std::size_t> (image.cols));
    const int cc = static_cast<int> (centre % static_cast<std::size_t> (image.cols));
    const int reach = static_cast<int> (std::ceil (radius));
    for (int r = std::max (0, cr - reach); r <= std::min (image.rows - 1, cr + reach); ++r)
      for (int c = std::max (0, cc - reach); c <= std::min (image.cols - 1, cc + reach); ++c)
        if ((r - cr) * (r - cr) + (c - cc) * (c - cc) <= radius * radius)
          image.valid[static_cast<std::size_t> (r) * static_cast<std::size_t> (image.cols) + static_cast<std::size_t> (c)] = 0;
  }
  // Facial hair: a rough random height field, smoothed over a few pixels, along the rays.
  std::vector<double> bumps;
  if (noise.bump_amplitude > 0.0 && bump_region.size () == pixels) {
    bumps.assign (pixels, 0.0);
    for (double& b : bumps)
      b = random.normal ();
    const int reach = std::max (1, static_cast<int> (std::round (noise.bump_scale_px)));
    std::vector<double> smoothed (pixels, 0.0);
    for (int r = 0; r < image.rows; ++r)
      for (int c = 0; c < image.cols; ++c) {
        double sum = 0.0;
        int count = 0;
        for (int dr = -reach; dr <= reach; ++dr)
          for (int dc = -reach; dc <= reach; ++dc) {
            const int rr = r + dr, cc = c + dc;
            if (rr < 0 || cc < 0 || rr >= image.rows || cc >= image.cols)
              continue;
            sum += bumps[static_cast<std::size_t> (rr) * static_cast<std::size_t> (image.cols) + static_cast<std::size_t> (cc)];
            ++count;
          }
        smoothed[static_cast<std::size_t> (r) * static_cast<std::size_t> (image.cols) + static_cast<std::size_t> (c)] =
          sum / std::sqrt (static_cast<double> (count));
      }
    bumps.swap (smoothed);
  }
  for (std::size_t p = 0; p < pixels; ++p) {
    if (!image.valid[p])
      continue;
    const Eigen::Index index = static_cast<Eigen::Index> (p);
    const Eigen::Vector3d ray = (image.points.col (index) - camera.position).normalized ();
    double offset = random.normal (0.0, noise.depth_sigma);
    if (!bumps.empty () && bump_region[p])
      offset -= noise.bump_amplitude * std::abs (bumps[p]);  // hair stands out towards the camera
    if (random.uniform () < noise.outlier_fraction)
      offset += random.uniform (-noise.outlier_max_offset, noise.outlier_max_offset);
    image.points.col (index) += offset * ray;
  }
}

} // namespace mlwave
} // namespace pcl
