#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/io/obj_io.h>

#include <filesystem>

namespace pcl {
namespace mlwave {

IctRegionSize
ictRegionSize (IctFaceRegion region)
{
  switch (region) {
    case IctFaceRegion::NarrowFace: return {6706, 6560};
    case IctFaceRegion::FullFace: return {9409, 9230};
  }
  throw InvalidInputError ("unknown ICT face region");
}

const std::array<int, 68>&
ictMultiPieVertices ()
{
  // ICT-FaceKit README, "Multi-PIE 68 point facial landmarks indices" (0-based).
  static const std::array<int, 68> vertices = {
    1225, 1888, 1052, 367,  1719, 1722, 2199, 1447, 966,  3661, 4390, 3927, 3924, 2608, 3272, 4088, 3443,
    268,  493,  1914, 2044, 1401, 3615, 4240, 4114, 2734, 2509, 978,  4527, 4942, 4857, 1140, 2075, 1147,
    4269, 3360, 1507, 1542, 1537, 1528, 1518, 1511, 3742, 3751, 3756, 3721, 3725, 3732, 5708, 5695, 2081,
    0,    4275, 6200, 6213, 6346, 6461, 5518, 5957, 5841, 5702, 5711, 5533, 6216, 6207, 6470, 5517, 5966};
  return vertices;
}

const std::vector<IctLandmark>&
ictLandmarks ()
{
  static const std::vector<IctLandmark> landmarks = [] {
    std::vector<IctLandmark> all;
    const std::array<int, 68>& multipie = ictMultiPieVertices ();
    for (int i = 0; i < 68; ++i)
      all.push_back ({multiPieLandmarkName (i), multipie[i]});
    // The Bosphorus points (subject's left = +x). Where a Multi-PIE point is the same anatomical point,
    // its vertex is reused; the comment names it.
    const std::vector<IctLandmark> bosphorus = {
      {"eyebrow_left_outer", multipie[26]},
      {"eyebrow_left_middle", multipie[24]},
      {"eyebrow_left_inner", multipie[22]},
      {"eyebrow_right_inner", multipie[21]},
      {"eyebrow_right_middle", multipie[19]},
      {"eyebrow_right_outer", multipie[17]},
      {"eye_left_outer_corner", multipie[45]},
      {"eye_left_inner_corner", multipie[42]},
      {"eye_right_inner_corner", multipie[39]},
      {"eye_right_outer_corner", multipie[36]},
      {"nose_saddle_left", 3533},   // (8.5, 32.9, 101.5) mm: inner-corner height, halfway to the midline
      {"nose_saddle_right", 1316},  // its mirror image
      {"nose_peak_left", 2305},     // (18.7, -3.6, 103.7) mm: alar crest, where the nose wing meets the cheek
      {"nose_tip", multipie[30]},
      {"nose_peak_right", 64},      // its mirror image
      {"mouth_left_corner", multipie[54]},
      {"upper_lip_outer_middle", multipie[51]},
      {"mouth_right_corner", multipie[48]},
      {"upper_lip_inner_middle", multipie[62]},
      {"lower_lip_inner_middle", multipie[66]},
      {"lower_lip_outer_middle", multipie[57]},
      {"chin_middle", 968},  // (0, -60.9, 110.5) mm: pogonion, the most anterior point of the chin's midline
    };
    all.insert (all.end (), bosphorus.begin (), bosphorus.end ());
    return all;
  }();
  return landmarks;
}

std::string
ictShapeDirectory (const std::string& ict_dir)
{
  const std::filesystem::path nested = std::filesystem::path (ict_dir) / "FaceXModel";
  std::error_code error;
  return std::filesystem::is_directory (nested, error) ? nested.string () : ict_dir;
}

Mesh
cropIctFaceRegion (const Mesh& full_mesh, IctFaceRegion region)
{
  const IctRegionSize size = ictRegionSize (region);
  if (full_mesh.numVertices () < size.vertices || full_mesh.numFaces () < static_cast<std::size_t> (size.polygons))
    throw InvalidInputError ("not an ICT-FaceKit mesh: " + std::to_string (full_mesh.numVertices ()) + " vertices and " +
                             std::to_string (full_mesh.numFaces ()) + " polygons");
  Mesh face;
  face.unit = full_mesh.unit;
  face.vertices = full_mesh.vertices.leftCols (size.vertices);
  for (int f = 0; f < size.polygons; ++f) {
    const PolygonView polygon = full_mesh.faces[f];
    for (int v : polygon)
      if (v >= size.vertices)
        throw InvalidInputError ("not an ICT-FaceKit mesh: face polygon " + std::to_string (f) + " uses vertex " +
                                 std::to_string (v) + " outside the face region");
    face.faces.add (polygon.begin (), polygon.end ());
  }
  face.convertTo (LengthUnit::Millimetre);
  return face;
}

Mesh
loadIctFaceRegion (const std::string& ict_dir, const std::string& name, IctFaceRegion region)
{
  const std::filesystem::path directory (ictShapeDirectory (ict_dir));
  std::filesystem::path path = directory / (name + ".obj.gz");
  std::error_code error;
  if (!std::filesystem::exists (path, error))
    path = directory / (name + ".obj");
  Mesh full = loadObj (path.string ());
  full.unit = LengthUnit::Centimetre;  // ICT-FaceKit is modelled in cm; OBJ carries no unit
  try {
    return cropIctFaceRegion (full, region);
  }
  catch (const InvalidInputError& problem) {
    throw FileError (path.string (), problem.what ());
  }
}

LandmarkSet
ictTemplateLandmarks (const Mesh& face_region)
{
  LandmarkSet landmarks;
  landmarks.setUnit (face_region.unit);
  for (const IctLandmark& landmark : ictLandmarks ()) {
    if (landmark.vertex >= face_region.numVertices ())
      throw InvalidInputError ("ICT landmark '" + landmark.name + "' (vertex " +
                               std::to_string (landmark.vertex) + ") is outside this face region");
    landmarks.add (landmark.name, face_region.vertices.col (landmark.vertex), landmark.vertex);
  }
  return landmarks;
}

IctTemplate
buildIctTemplate (const std::string& ict_dir, const IctTemplateOptions& options)
{
  IctTemplate result;
  result.registered_template = loadIctFaceRegion (ict_dir, "generic_neutral_mesh", options.region);
  result.template_landmarks = ictTemplateLandmarks (result.registered_template);
  result.resampler = std::make_shared<const GridResampler> (result.registered_template, options.grid, options.resampler);
  result.face_template = buildFaceTemplate (*result.resampler, result.registered_template.vertices,
                                            result.template_landmarks, options.regions);
  return result;
}

FaceTemplate
buildIctFaceTemplate (const std::string& ict_dir, const IctTemplateOptions& options)
{
  return buildIctTemplate (ict_dir, options).face_template;
}

} // namespace mlwave
} // namespace pcl
