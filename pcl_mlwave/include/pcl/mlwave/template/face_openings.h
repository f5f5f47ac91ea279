#pragma once
// Output meshes of a face on the template grid: which masked grid vertices are the eye and mouth openings, which
// lie beyond the face outline, and the surface the user gets with the openings kept or filled.

#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/common/mesh.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief What an output mesh does with the grid vertices that carry no data (the template mask). */
enum class HoleMode
{
  /** The eye and mouth openings stay open (with 45-degree borders); every other masked vertex inside the face
    * outline (nostrils, folds, the staircase rims) is filled. The default of the tools. */
  Keep,
  /** Every masked vertex inside the face outline is filled: one surface without holes. */
  Fill
};

/** \brief "keep" or "fill"; throws InvalidInputError naming the value otherwise. */
HoleMode
parseHoleMode (const std::string& text);

const char*
toString (HoleMode mode);

/** \brief The masked grid vertices of a template, sorted by what they are. Flags are one per grid vertex. */
struct MaskRegions
{
  /** Masked and joined to the grid's border through masked 4-neighbours: beyond the face outline. */
  std::vector<std::uint8_t> outside;
  /** Masked, not outside, and in the 8-connected masked piece nearest the grid point midway between the corners of
    * an eye (eye_left/right_inner/outer_corner) or of the mouth (mouth_left/right_corner), within a quarter of
    * their distance. On the ICT template: the two eye holes and the line between the closed lips. */
  std::vector<std::uint8_t> openings;
  /** Vertices of each opening found (0 to 3 of them: left eye, right eye, mouth, in that order). */
  std::vector<int> opening_sizes;
  /** Masked vertices that are neither outside nor in an opening (always filled). */
  int interior_filled = 0;
};

/** \brief Sorts the template's masked vertices; an opening whose corner landmarks are missing or whose midpoint
  * is not masked (closed eyes on the template) is not found and so is not kept open. */
MaskRegions
maskRegions (const FaceTemplate& face_template);

/** \brief The polygons of the output mesh. A grid quad is kept when none of its corners is excluded (outside,
  * and with HoleMode::Keep in an opening); a quad with exactly one excluded corner becomes the triangle of the
  * other three, which cuts the grid's staircase borders at 45 degrees. Quads counter-clockwise as gridQuads. */
PolygonList
outputFaces (const FaceTemplate& face_template, const MaskRegions& regions, HoleMode mode);

/** \brief \a geometry (3 x grid vertices) with every masked vertex that outputFaces uses replaced by the
  * harmonic fill of the unmasked ones (the discrete Laplace equation on the 4-neighbour grid, unmasked vertices
  * as Dirichlet data: a smooth membrane, whatever the model put there); other vertices unchanged. Throws
  * InvalidInputError when the sizes disagree. */
Eigen::Matrix3Xd
harmonicFill (const FaceTemplate& face_template, const MaskRegions& regions, HoleMode mode,
              const Eigen::Matrix3Xd& geometry);

/** \brief The user's mesh: every grid vertex (grid order, so per-vertex files stay aligned), harmonicFill
  * geometry, outputFaces, and Mesh::mask = the template mask (1: filled, no data behind the vertex). */
Mesh
outputMesh (const FaceTemplate& face_template, const Eigen::Matrix3Xd& geometry, HoleMode mode);

} // namespace mlwave
} // namespace pcl
