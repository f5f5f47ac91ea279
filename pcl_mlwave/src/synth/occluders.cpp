#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/occluders.h>

#include <Eigen/Geometry>

#include <cmath>

namespace pcl {
namespace mlwave {

namespace {
constexpr double kPi = 3.14159265358979323846;

/** A capsule-like finger: an ellipsoid from \a base along \a direction. */
Mesh
finger (const Eigen::Vector3d& base, const Eigen::Vector3d& direction, const Eigen::Vector3d& normal, double length,
        double radius)
{
  const Eigen::Vector3d along = direction.normalized ();
  const Eigen::Vector3d side = normal.cross (along).normalized ();
  Eigen::Matrix3d axes;
  axes << along * (length / 2), side * radius, normal.normalized () * (radius * 0.8);
  return makeEllipsoid (base + along * (length / 2), axes, 16, 8);
}

/** A hand whose palm is centred at \a centre, fingers pointing along \a fingers, palm normal \a normal. */
Mesh
hand (const Eigen::Vector3d& centre, const Eigen::Vector3d& fingers, const Eigen::Vector3d& normal, double scale)
{
  const Eigen::Vector3d along = fingers.normalized ();
  const Eigen::Vector3d side = normal.cross (along).normalized ();
  Eigen::Matrix3d palm_axes;
  palm_axes << along * (45.0 * scale), side * (42.0 * scale), normal.normalized () * (12.0 * scale);
  Mesh result = makeEllipsoid (centre, palm_axes);
  for (int k = 0; k < 4; ++k) {
    const double offset = (-1.5 + k) * 18.0 * scale;
    const double length = (k == 0 || k == 3 ? 62.0 : 75.0) * scale;
    appendMesh (result, finger (centre + along * (35.0 * scale) + side * offset, along, normal, length, 9.5 * scale));
  }
  return result;
}

Eigen::Matrix3d
tilt (SeededRandom& random, const Eigen::Vector3d& axis, double max_degrees)
{
  return Eigen::AngleAxisd (random.uniform (-max_degrees, max_degrees) * kPi / 180.0, axis.normalized ()).toRotationMatrix ();
}
} // namespace

Eigen::Vector3d
FaceFrame::across () const
{
  return (left_eye - right_eye).normalized ();
}

Eigen::Vector3d
FaceFrame::up () const
{
  const Eigen::Vector3d raw = 0.5 * (left_eye + right_eye) - mouth;
  return (raw - raw.dot (across ()) * across ()).normalized ();
}

void
appendMesh (Mesh& whole, const Mesh& part)
{
  const int offset = static_cast<int> (whole.numVertices ());
  whole.vertices.conservativeResize (3, whole.numVertices () + part.numVertices ());
  whole.vertices.rightCols (part.numVertices ()) = part.vertices;
  for (std::size_t f = 0; f < part.faces.size (); ++f) {
    std::vector<int> polygon (part.faces[f].begin (), part.faces[f].end ());
    for (int& v : polygon)
      v += offset;
    whole.faces.add (polygon.begin (), polygon.end ());
  }
}

Mesh
makeEllipsoid (const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes, int slices, int stacks)
{
  Mesh mesh;
  mesh.vertices.resize (3, 2 + slices * (stacks - 1));
  mesh.vertices.col (0) = centre + axes.col (2);
  mesh.vertices.col (1) = centre - axes.col (2);
  for (int i = 1; i < stacks; ++i) {
    const double theta = kPi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2.0 * kPi * j / slices;
      mesh.vertices.col (2 + (i - 1) * slices + j) =
        centre + axes * Eigen::Vector3d (std::sin (theta) * std::cos (phi), std::sin (theta) * std::sin (phi), std::cos (theta));
    }
  }
  const auto ring = [&] (int i, int j) { return 2 + (i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) {
    mesh.faces.add ({0, ring (1, j), ring (1, j + 1)});
    mesh.faces.add ({1, ring (stacks - 1, j + 1), ring (stacks - 1, j)});
    for (int i = 1; i + 1 < stacks; ++i)
      mesh.faces.add ({ring (i, j), ring (i + 1, j), ring (i + 1, j + 1), ring (i, j + 1)});
  }
  return mesh;
}

Mesh
makeTube (const Eigen::Matrix3Xd& path, double radius, bool closed, int sides)
{
  const Eigen::Index n = path.cols ();
  if (n < 2)
    throw InvalidInputError ("a tube needs at least two path points");
  Mesh mesh;
  mesh.vertices.resize (3, n * sides);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index prev = closed ? (i + n - 1) % n : std::max<Eigen::Index> (i - 1, 0);
    const Eigen::Index next = closed ? (i + 1) % n : std::min<Eigen::Index> (i + 1, n - 1);
    const Eigen::Vector3d tangent = (path.col (next) - path.col (prev)).normalized ();
    const Eigen::Vector3d helper = std::abs (tangent.z ()) < 0.9 ? Eigen::Vector3d::UnitZ () : Eigen::Vector3d::UnitX ();
    const Eigen::Vector3d u = tangent.cross (helper).normalized ();
    const Eigen::Vector3d v = tangent.cross (u);
    for (int k = 0; k < sides; ++k) {
      const double angle = 2.0 * kPi * k / sides;
      mesh.vertices.col (i * sides + k) = path.col (i) + radius * (std::cos (angle) * u + std::sin (angle) * v);
    }
  }
  const Eigen::Index segments = closed ? n : n - 1;
  for (Eigen::Index i = 0; i < segments; ++i)
    for (int k = 0; k < sides; ++k) {
      const int a = static_cast<int> (i * sides + k), b = static_cast<int> (i * sides + (k + 1) % sides);
      const int c = static_cast<int> (((i + 1) % n) * sides + (k + 1) % sides), d = static_cast<int> (((i + 1) % n) * sides + k);
      mesh.faces.add ({a, b, c, d});
    }
  if (!closed) {  // caps
    std::vector<int> first, last;
    for (int k = 0; k < sides; ++k) {
      first.push_back (sides - 1 - k);
      last.push_back (static_cast<int> ((n - 1) * sides + k));
    }
    mesh.faces.add (first.begin (), first.end ());
    mesh.faces.add (last.begin (), last.end ());
  }
  return mesh;
}

namespace {
/** The rim path around one eye: a rounded rectangle in the plane facing the camera. */
Eigen::Matrix3Xd
rimPath (const Eigen::Vector3d& centre, const Eigen::Vector3d& across, const Eigen::Vector3d& up, double half_width,
         double half_height)
{
  const int points = 32;
  Eigen::Matrix3Xd path (3, points);
  for (int k = 0; k < points; ++k) {
    const double angle = 2.0 * kPi * k / points;
    // A superellipse (exponent 4) looks like a spectacle rim.
    const double c = std::cos (angle), s = std::sin (angle);
    const double x = std::copysign (std::pow (std::abs (c), 0.5), c), y = std::copysign (std::pow (std::abs (s), 0.5), s);
    path.col (k) = centre + across * (half_width * x) + up * (half_height * y);
  }
  return path;
}

struct GlassesGeometry
{
  Eigen::Vector3d left, right, across, up, front;
  double half_width, half_height;
};

GlassesGeometry
placeGlasses (const FaceFrame& face, SeededRandom& random)
{
  GlassesGeometry g;
  g.front = face.towardsCamera ();
  const Eigen::Matrix3d r = tilt (random, g.front, 4.0);
  g.across = r * face.across ();
  g.up = r * face.up ();
  const double forward = random.uniform (10.0, 15.0);
  const double drop = random.uniform (-3.0, 2.0);
  g.left = face.left_eye + g.front * forward + g.up * drop;
  g.right = face.right_eye + g.front * forward + g.up * drop;
  g.half_width = random.uniform (23.0, 28.0);
  g.half_height = random.uniform (15.0, 20.0);
  return g;
}
} // namespace

Mesh
makeOccluder (Occlusion type, const FaceFrame& face, SeededRandom& random, const TriangleMeshSearch* skin)
{
  const Eigen::Vector3d front = face.towardsCamera ();
  const Eigen::Vector3d across = face.across (), up = face.up ();
  switch (type) {
    case Occlusion::Eye: {
      const Eigen::Vector3d centre = 0.5 * (face.left_eye + face.right_eye) + front * random.uniform (18.0, 28.0) +
                                     up * random.uniform (-4.0, 4.0);
      // The hand comes from the side: fingers across the face, palm towards the face.
      const Eigen::Matrix3d r = tilt (random, front, 15.0);
      return hand (centre - across * 30.0, r * across, front, random.uniform (0.95, 1.1));
    }
    case Occlusion::Mouth: {
      const Eigen::Vector3d centre = face.mouth + front * random.uniform (20.0, 30.0) + up * random.uniform (-5.0, 5.0);
      const Eigen::Matrix3d r = tilt (random, front, 20.0);
      return hand (centre - across * 30.0, r * across, front, random.uniform (0.95, 1.1));
    }
    case Occlusion::Glasses: {
      const GlassesGeometry g = placeGlasses (face, random);
      Mesh glasses = makeTube (rimPath (g.left, g.across, g.up, g.half_width, g.half_height), 1.8, true);
      appendMesh (glasses, makeTube (rimPath (g.right, g.across, g.up, g.half_width, g.half_height), 1.8, true));
      Eigen::Matrix3Xd bridge (3, 3);
      const Eigen::Vector3d middle = 0.5 * (g.left + g.right);
      bridge << g.right + g.across * g.half_width, middle + g.up * 4.0, g.left - g.across * g.half_width;
      appendMesh (glasses, makeTube (bridge, 1.5, false));
      for (const Eigen::Vector3d& side : {Eigen::Vector3d (g.left + g.across * g.half_width), Eigen::Vector3d (g.right - g.across * g.half_width)}) {
        Eigen::Matrix3Xd temple (3, 2);
        temple << side, side - front * 90.0 + (side - middle).normalized () * 8.0;
        appendMesh (glasses, makeTube (temple, 1.5, false));
      }
      return glasses;
    }
    case Occlusion::Hair: {
      // Strands hang from above the forehead, a few mm in front of the skin, swept sideways.
      const Eigen::Vector3d eyes = 0.5 * (face.left_eye + face.right_eye);
      const double eye_distance = (face.left_eye - face.right_eye).norm ();
      Mesh hair;
      const int strands = 45 + static_cast<int> (random.uniform () * 15);
      for (int s = 0; s < strands; ++s) {
        const double x = random.uniform (-1.3, 1.3) * eye_distance;
        const double length = random.uniform (35.0, 60.0);
        const double sweep = random.uniform (-0.5, 0.5);
        Eigen::Matrix3Xd path (3, 8);
        for (int k = 0; k < 8; ++k) {
          const double t = k / 7.0;
          // Height above the eyes from 75 mm down to about the brows.
          const double height = 75.0 - t * length;
          const Eigen::Vector3d in_plane = eyes + across * (x + sweep * t * 30.0) + up * height;
          const double lift = random.uniform (2.0, 6.0);
          const auto hit = skin ? skin->firstHit (in_plane + front * 400.0, -front) : std::nullopt;
          if (skin && !hit) {
            path.conservativeResize (3, k);  // the strand ends where the head does
            break;
          }
          // Without a skin surface, a generic forehead: 25 mm in front of the eyes, curving away at the sides.
          const double depth = 25.0 - 0.25 * std::pow (std::abs (x + sweep * t * 30.0) / 10.0, 2.0);
          path.col (k) = hit ? Eigen::Vector3d (hit->point + front * lift) : Eigen::Vector3d (in_plane + front * depth);
        }
        if (path.cols () < 2)
          continue;
        appendMesh (hair, makeTube (path, random.uniform (2.0, 3.5), false, 6));
      }
      return hair;
    }
  }
  throw InvalidInputError ("unknown occlusion type");
}

Mesh
makeGlassesLenses (const FaceFrame& face, SeededRandom& random)
{
  const GlassesGeometry g = placeGlasses (face, random);
  Mesh lenses;
  for (const Eigen::Vector3d& centre : {g.left, g.right}) {
    Eigen::Matrix3d axes;
    axes << g.across * g.half_width, g.up * g.half_height, g.front * 1.0;
    appendMesh (lenses, makeEllipsoid (centre, axes, 24, 6));
  }
  return lenses;
}

} // namespace mlwave
} // namespace pcl
