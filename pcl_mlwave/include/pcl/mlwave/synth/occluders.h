#pragma once

#include <pcl/mlwave/common/mesh.h>
#include <pcl/mlwave/template/occlusion.h>
#include <pcl/mlwave/synth/seeded_random.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <Eigen/Core>

#include <string>

namespace pcl {
namespace mlwave {

/** \brief Where an occluder goes: face landmarks in world coordinates (mm) and the direction the camera looks. */
struct FaceFrame
{
  Eigen::Vector3d left_eye = Eigen::Vector3d::Zero ();   ///< subject's left eye centre
  Eigen::Vector3d right_eye = Eigen::Vector3d::Zero ();
  Eigen::Vector3d nose_tip = Eigen::Vector3d::Zero ();
  Eigen::Vector3d mouth = Eigen::Vector3d::Zero ();      ///< mouth centre
  Eigen::Vector3d view = Eigen::Vector3d::UnitZ ();      ///< from the camera towards the face

  /** Unit vectors of the face: across (right eye to left eye), up (mouth to eyes), and towards the camera. */
  Eigen::Vector3d across () const;
  Eigen::Vector3d up () const;
  Eigen::Vector3d towardsCamera () const { return -view.normalized (); }
};

/** \brief An occluder mesh in front of the face, randomly varied in size, offset and tilt by \a random.
  *
  * - Eye / Mouth: a hand, modelled as a flattened ellipsoid palm with four finger capsules, 10-25 mm in
  *   front of the skin, covering both eyes / the mouth.
  * - Glasses: two rims (tubes around each eye), a bridge and temples, about 12 mm in front of the eyes. The
  *   lenses are separate (see makeGlassesLenses) because scanners see through or fail on them.
  * - Hair: strands hanging over the forehead, draped 2-6 mm in front of \a skin when given (the face surface);
  *   without it they follow a generic forehead curvature.
  */
Mesh
makeOccluder (Occlusion type, const FaceFrame& face, SeededRandom& random, const TriangleMeshSearch* skin = nullptr);

/** \brief The two lens surfaces of the glasses made by makeOccluder with the same random state. */
Mesh
makeGlassesLenses (const FaceFrame& face, SeededRandom& random);

/** \brief Appends \a part to \a whole (vertices and faces, indices shifted). */
void
appendMesh (Mesh& whole, const Mesh& part);

/** \brief A closed ellipsoid (UV sphere) with semi-axes along the columns of \a axes, centred at \a centre. */
Mesh
makeEllipsoid (const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes, int slices = 24, int stacks = 12);

/** \brief A closed tube of \a radius along the polyline \a path (closed when \a closed). */
Mesh
makeTube (const Eigen::Matrix3Xd& path, double radius, bool closed, int sides = 8);

} // namespace mlwave
} // namespace pcl
