#pragma once

#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/template/face_template_builder.h>
#include <pcl/mlwave/template/grid_resampler.h>
#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/common/mesh.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief Which part of the ICT-FaceKit face is the registered template.
  *
  * The narrow face area (vertices 0..6705, polygons 0..6559) is the default: the full face area
  * (0..9408, 0..9229) adds ears, neck and the sides of the head, which take about two thirds of the grid
  * after the projection (the face itself is then sampled at about 4.5 mm instead of 2 mm) and fold behind
  * the chin and ears.
  */
enum class IctFaceRegion { NarrowFace, FullFace };

/** \brief Vertex and polygon counts of an ICT face region (a prefix of the full mesh in both). */
struct IctRegionSize
{
  int vertices;
  int polygons;
};

/** \brief The size of \a region: narrow face 6706 / 6560, full face 9409 / 9230. */
IctRegionSize
ictRegionSize (IctFaceRegion region);

/** \brief One named landmark of the ICT template, on a vertex of the face region. */
struct IctLandmark
{
  std::string name;
  int vertex;
};

/** \brief The 90 template landmarks on ICT-FaceKit vertices.
  *
  * First the 68 Multi-PIE points of the ICT README ("multipie_00" .. "multipie_67"; 0-16 jaw from the
  * subject's right, 17-21 right brow, 22-26 left brow, 27-30 nose ridge, 31-35 nose base, 36-41 right eye,
  * 42-47 left eye, 48-59 outer lips, 60-67 inner lips; "right" and "left" are the subject's, the subject's
  * left is +x in ICT). Then 22 points for the Bosphorus labels, named after what they are; 19 coincide with
  * a Multi-PIE point, 5 are ICT vertices picked for them (see docs/ARCHITECTURE.md (section "The face template on the wavelet grid")):
  * nose_saddle_left/right (3533 / 1316: nearest in the frontal plane to the point at the height of the inner
  * eye corners halfway between the midline and the inner eye corner), nose_peak_left/right (2305 / 64: the
  * alar crest, the most lateral point where the nose wing meets the cheek), chin_middle (968: the pogonion,
  * the most anterior midline point of the chin; Multi-PIE 8 is the menton 15 mm lower).
  */
const std::vector<IctLandmark>&
ictLandmarks ();

/** \brief The 68 Multi-PIE vertex indices from the ICT-FaceKit README, in Multi-PIE order. */
const std::array<int, 68>&
ictMultiPieVertices ();

/** \brief Options of the ICT template; the defaults are the ones the model uses. */
struct IctTemplateOptions
{
  IctFaceRegion region = IctFaceRegion::NarrowFace;
  GridSize grid;
  /** ICT faces look along +z with +y up; those are GridResamplerOptions' defaults. */
  GridResamplerOptions resampler;
  FaceRegionOptions regions;
};

/** \brief The directory holding the ICT-FaceKit shapes: \a ict_dir/FaceXModel, or \a ict_dir itself. */
std::string
ictShapeDirectory (const std::string& ict_dir);

/** \brief Loads the ICT shape \a name ("generic_neutral_mesh", "identity000", "jawOpen", ...; .obj.gz or
  * .obj), keeps \a region and converts it from cm to mm. Throws FileError when the file is missing. */
Mesh
loadIctFaceRegion (const std::string& ict_dir, const std::string& name, IctFaceRegion region = IctFaceRegion::NarrowFace);

/** \brief The \a region of an already loaded full ICT mesh (any unit; the result is in mm). Throws
  * InvalidInputError when \a full_mesh is not an ICT topology. */
Mesh
cropIctFaceRegion (const Mesh& full_mesh, IctFaceRegion region);

/** \brief The 90 landmarks of ictLandmarks() on \a face_region (vertex indices and positions). */
LandmarkSet
ictTemplateLandmarks (const Mesh& face_region);

/** \brief Everything made from ICT-FaceKit: the registered template, its landmarks, the resampling operator
  * and the face template on the grid. */
struct IctTemplate
{
  Mesh registered_template;
  LandmarkSet template_landmarks;
  std::shared_ptr<const GridResampler> resampler;
  FaceTemplate face_template;
};

/** \brief Builds the ICT template from the neutral mesh in \a ict_dir. */
IctTemplate
buildIctTemplate (const std::string& ict_dir, const IctTemplateOptions& options = IctTemplateOptions ());

/** \brief buildIctTemplate (ict_dir, options).face_template. */
FaceTemplate
buildIctFaceTemplate (const std::string& ict_dir, const IctTemplateOptions& options = IctTemplateOptions ());

} // namespace mlwave
} // namespace pcl
