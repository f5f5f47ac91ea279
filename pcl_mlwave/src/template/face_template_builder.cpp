#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_template_builder.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <optional>

namespace pcl {
namespace mlwave {

namespace {
using Point2 = Eigen::Vector2d;

double
cross (const Point2& o, const Point2& a, const Point2& b)
{
  return (a.x () - o.x ()) * (b.y () - o.y ()) - (a.y () - o.y ()) * (b.x () - o.x ());
}

/** Counter-clockwise convex hull (Andrew's monotone chain); collinear points dropped. */
std::vector<Point2>
convexHull (std::vector<Point2> points)
{
  std::sort (points.begin (), points.end (),
             [] (const Point2& a, const Point2& b) { return a.x () < b.x () || (a.x () == b.x () && a.y () < b.y ()); });
  if (points.size () < 3)
    return points;
  std::vector<Point2> hull (2 * points.size ());
  std::size_t k = 0;
  for (const Point2& p : points) {
    while (k >= 2 && cross (hull[k - 2], hull[k - 1], p) <= 0)
      --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size () - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross (hull[k - 2], hull[k - 1], points[i]) <= 0)
      --k;
    hull[k++] = points[i];
  }
  hull.resize (k - 1);
  return hull;
}

double
segmentDistance (const Point2& p, const Point2& a, const Point2& b)
{
  const Point2 ab = b - a;
  const double length = ab.squaredNorm ();
  const double t = length > 0.0 ? std::clamp ((p - a).dot (ab) / length, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm ();
}

/** Distance from \a p to the convex polygon \a hull (0 inside). */
double
hullDistance (const Point2& p, const std::vector<Point2>& hull)
{
  if (hull.size () == 1)
    return (p - hull[0]).norm ();
  bool inside = hull.size () >= 3;
  double nearest = std::numeric_limits<double>::infinity ();
  for (std::size_t i = 0; i < hull.size (); ++i) {
    const Point2& a = hull[i];
    const Point2& b = hull[(i + 1) % hull.size ()];
    if (cross (a, b, p) < 0)
      inside = false;
    nearest = std::min (nearest, segmentDistance (p, a, b));
  }
  return inside ? 0.0 : nearest;
}

std::vector<int>
range (int first, int last)
{
  std::vector<int> indices;
  for (int i = first; i <= last; ++i)
    indices.push_back (i);
  return indices;
}

std::vector<int>
join (std::initializer_list<std::vector<int>> parts)
{
  std::vector<int> all;
  for (const auto& part : parts)
    all.insert (all.end (), part.begin (), part.end ());
  return all;
}

/** The landmark-fixed frame of the grid plane, in units of the outer interocular distance. */
class FaceFrame
{
public:
  FaceFrame (const std::vector<Point2>& multipie)
  {
    const Point2 right_eye = multipie[36], left_eye = multipie[45];
    origin_ = 0.5 * (right_eye + left_eye);
    scale_ = (left_eye - right_eye).norm ();
    if (!(scale_ > 0.0))
      throw InvalidInputError ("face regions: the outer eye corners share one grid position");
    x_ = (left_eye - right_eye) / scale_;
    const Point2 mouth = 0.5 * (multipie[51] + multipie[57]);
    Point2 up = origin_ - mouth;
    up -= up.dot (x_) * x_;
    if (!(up.norm () > 0.0))
      throw InvalidInputError ("face regions: the mouth lies on the line through the eye corners");
    y_ = up.normalized ();
  }

  Point2
  operator() (const Point2& grid_position) const
  {
    const Point2 d = grid_position - origin_;
    return Point2 (d.dot (x_), d.dot (y_)) / scale_;
  }

private:
  Point2 origin_, x_, y_;
  double scale_ = 1.0;
};

/** Bilinear weights at \a position corrected to reproduce \a target exactly on \a geometry (see buildFaceTemplate). */
std::vector<GridWeight>
exactLandmarkWeights (const GridSize& grid, const Eigen::Matrix3Xd& geometry, const Point2& position,
                      const Eigen::Vector3d& target)
{
  const double row = std::clamp (position.x (), 0.0, grid.rows - 1.0);
  const double col = std::clamp (position.y (), 0.0, grid.cols - 1.0);
  const int r0 = std::min (static_cast<int> (std::floor (row)), grid.rows - 2);
  const int c0 = std::min (static_cast<int> (std::floor (col)), grid.cols - 2);
  std::vector<int> support;
  for (int r = r0 - 1; r <= r0 + 2; ++r)
    for (int c = c0 - 1; c <= c0 + 2; ++c)
      if (grid.contains (r, c))
        support.push_back (static_cast<int> (grid.index (r, c)));
  const Eigen::Index k = static_cast<Eigen::Index> (support.size ());
  Eigen::VectorXd w0 = Eigen::VectorXd::Zero (k);
  for (const GridWeight& w : bilinearStencil (grid, row, col))
    w0[std::find (support.begin (), support.end (), w.vertex) - support.begin ()] = w.weight;
  // Constraints A w = b: the 3 coordinates (relative to the target, for conditioning) and the sum of weights.
  Eigen::MatrixXd constraints (4, k);
  for (Eigen::Index i = 0; i < k; ++i) {
    constraints.block<3, 1> (0, i) = geometry.col (support[i]) - target;
    constraints (3, i) = 1.0;
  }
  const Eigen::Vector4d wanted (0.0, 0.0, 0.0, 1.0);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd (constraints, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd w = w0 + svd.solve (wanted - constraints * w0);
  std::vector<GridWeight> weights;
  for (Eigen::Index i = 0; i < k; ++i)
    if (w[i] != 0.0)
      weights.push_back ({support[i], w[i]});
  return weights;
}
} // namespace

std::string
multiPieLandmarkName (int i)
{
  if (i < 0 || i > 67)
    throw InvalidInputError ("Multi-PIE landmarks are numbered 0..67, not " + std::to_string (i));
  char name[16];
  std::snprintf (name, sizeof (name), "multipie_%02d", i);
  return name;
}

FaceTemplate
buildFaceTemplate (const GridResampler& resampler, const Eigen::Matrix3Xd& mean_template,
                   const LandmarkSet& template_landmarks, const FaceRegionOptions& options)
{
  if (mean_template.cols () != resampler.numTemplateVertices ())
    throw InvalidInputError ("buildFaceTemplate: " + std::to_string (mean_template.cols ()) +
                             " mean template vertices for a resampler of " +
                             std::to_string (resampler.numTemplateVertices ()));
  const GridSize& grid = resampler.grid ();
  const std::vector<std::uint8_t>& mask = resampler.mask ();
  const Eigen::Matrix3Xd neutral = resampler.resample (mean_template);
  FaceTemplate result (grid, neutral, mask);

  // Landmarks: the bilinear weights of the landmark's grid position, plus the least-norm change of the
  // weights over the 4 x 4 grid vertices around it (weights still summing to 1) that puts the landmark
  // exactly on its mean-template position. Hidden landmarks (eyelid margins behind a fold) and pits smaller
  // than the grid spacing (eye and mouth corners) are reproduced instead of being cut off by interpolation.
  std::vector<std::optional<Point2>> multipie_positions (68);
  for (const Landmark& landmark : template_landmarks) {
    Point2 position;
    Eigen::Vector3d target;
    if (landmark.vertex_index >= 0) {
      if (landmark.vertex_index >= resampler.numTemplateVertices ())
        throw InvalidInputError ("template landmark '" + landmark.name + "' names vertex " +
                                 std::to_string (landmark.vertex_index) + " of " +
                                 std::to_string (resampler.numTemplateVertices ()));
      position = resampler.templateGridPositions ().col (landmark.vertex_index);
      target = mean_template.col (landmark.vertex_index);
    }
    else {
      position = resampler.gridPosition (landmark.position);
      target = landmark.position;
    }
    for (int i = 0; i < 68; ++i)
      if (landmark.name == multiPieLandmarkName (i))
        multipie_positions[i] = position;
    const std::vector<GridWeight> weights = exactLandmarkWeights (grid, neutral, position, target);
    result.addLandmark (landmark.name, weights);
  }

  // Regions, in the landmark frame of the grid plane.
  std::vector<Point2> multipie (68);
  std::string missing;
  for (int i = 5; i < 60; ++i) {
    if (multipie_positions[i])
      multipie[i] = *multipie_positions[i];
    else
      missing += (missing.empty () ? "" : ", ") + multiPieLandmarkName (i);
  }
  if (!missing.empty ())
    throw InvalidInputError ("buildFaceTemplate: the face regions need the template landmarks " + missing);
  const FaceFrame frame (multipie);
  auto hullOf = [&] (const std::vector<int>& indices) {
    std::vector<Point2> points;
    for (int i : indices)
      points.push_back (frame (multipie[i]));
    return convexHull (points);
  };
  auto extent = [&] (const std::vector<int>& indices, bool lowest) {
    double value = lowest ? std::numeric_limits<double>::infinity () : -std::numeric_limits<double>::infinity ();
    for (int i : indices)
      value = lowest ? std::min (value, frame (multipie[i]).y ()) : std::max (value, frame (multipie[i]).y ());
    return value;
  };
  const std::vector<int> right_eye = range (36, 41), left_eye = range (42, 47), nose = range (27, 35);
  const std::vector<int> outer_lips = range (48, 59), right_brow = range (17, 21), left_brow = range (22, 26);
  const std::vector<std::vector<Point2>> detail_hulls = {hullOf (right_eye), hullOf (left_eye), hullOf (nose), hullOf (outer_lips)};
  const std::vector<std::vector<Point2>> eye_hulls = {hullOf (join ({right_brow, right_eye})), hullOf (join ({left_brow, left_eye}))};
  const std::vector<Point2> mouth_hull = hullOf (join ({outer_lips, range (31, 35), range (5, 11)}));
  const std::vector<int> eyes = join ({right_eye, left_eye}), brows = join ({right_brow, left_brow});
  const double glasses_low = extent (eyes, true) - options.glasses_below;
  const double glasses_high = extent (brows, false) + options.glasses_above;
  const double hair_low = extent (brows, false) + options.hair_above;

  auto near = [] (const Point2& p, const std::vector<std::vector<Point2>>& hulls, double margin) {
    return std::any_of (hulls.begin (), hulls.end (), [&] (const std::vector<Point2>& hull) { return hullDistance (p, hull) <= margin; });
  };
  std::vector<int> detail, unoccluded_eye, unoccluded_glasses, unoccluded_mouth, unoccluded_hair;
  for (Eigen::Index g = 0; g < grid.numVertices (); ++g) {
    if (mask[g])
      continue;
    const Point2 p = frame (Point2 (grid.rowOf (g), grid.colOf (g)));
    const int vertex = static_cast<int> (g);
    if (near (p, detail_hulls, options.detail_margin))
      detail.push_back (vertex);
    if (!near (p, eye_hulls, options.eye_margin))
      unoccluded_eye.push_back (vertex);
    if (p.y () < glasses_low || p.y () > glasses_high)
      unoccluded_glasses.push_back (vertex);
    if (hullDistance (p, mouth_hull) > options.mouth_margin)
      unoccluded_mouth.push_back (vertex);
    if (p.y () <= hair_low)
      unoccluded_hair.push_back (vertex);
  }
  result.setRegion (FaceTemplate::kCharacteristicDetailRegion, detail);
  result.setRegion (FaceTemplate::unoccludedRegionName (Occlusion::Eye), unoccluded_eye);
  result.setRegion (FaceTemplate::unoccludedRegionName (Occlusion::Glasses), unoccluded_glasses);
  result.setRegion (FaceTemplate::unoccludedRegionName (Occlusion::Mouth), unoccluded_mouth);
  result.setRegion (FaceTemplate::unoccludedRegionName (Occlusion::Hair), unoccluded_hair);
  return result;
}

} // namespace mlwave
} // namespace pcl
