#pragma once

#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/template/grid_resampler.h>
#include <pcl/mlwave/common/landmark_set.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief Sizes of the landmark-defined regions, in units of the outer interocular distance d (the distance
  * between the grid positions of multipie_36 and multipie_45; about 90 mm on an adult face).
  *
  * Every region is defined in the grid plane, in a frame fixed by the landmarks: x from the subject's right
  * outer eye corner to the left one, y perpendicular to it towards the forehead (away from the mouth),
  * origin between the outer eye corners. "hull(S) + m" is the set of grid positions within m of the convex
  * hull of the Multi-PIE landmarks S.
  */
struct FaceRegionOptions
{
  /** Characteristic detail region (paper Fig. 3): hull(eye 36-41) + m, hull(eye 42-47) + m,
    * hull(nose 27-35) + m and hull(outer lips 48-59) + m. */
  double detail_margin = 0.10;
  /** Eye occlusion (a hand over an eye; which eye varies, so both are removed):
    * hull(brow 17-21, eye 36-41) + m and hull(brow 22-26, eye 42-47) + m are occluded. */
  double eye_margin = 0.12;
  /** Glasses: the band across the whole face from m_below under the lowest eye landmark (36-47) to
    * m_above over the highest eyebrow landmark (17-26) is occluded (lenses, bridge and temple arms). */
  double glasses_below = 0.15;
  double glasses_above = 0.05;
  /** Mouth occlusion (a hand over the mouth): hull(lips 48-59, nose base 31-35, chin contour 5-11) + m. */
  double mouth_margin = 0.10;
  /** Hair: everything more than m above the highest eyebrow landmark (17-26) is occluded (the forehead). */
  double hair_above = 0.05;
};

/** \brief The Multi-PIE landmark name of index \a i (0..67): "multipie_00" .. "multipie_67". */
std::string
multiPieLandmarkName (int i);

/** \brief Builds a FaceTemplate from a resampler and a registered template.
  *
  * \param[in] resampler the resampling operator of the template's topology.
  * \param[in] mean_template the template geometry that becomes the grid's neutral geometry
  *   (3 x template vertices, mm).
  * \param[in] template_landmarks named landmarks on the template: a vertex_index >= 0 names a template
  *   vertex, otherwise the position is used. Each becomes a sparse combination of grid vertices: the
  *   bilinear weights of its grid position plus the least-norm change of the weights of the 4 x 4 grid
  *   vertices around it (still summing to 1) that reproduces its mean-template position exactly; masked
  *   vertices may take part (their values are fixed linear functions of the template too). The regions
  *   need the Multi-PIE names "multipie_05" .. "multipie_59" listed in FaceRegionOptions.
  * Throws InvalidInputError for mismatched sizes or missing Multi-PIE landmarks.
  */
FaceTemplate
buildFaceTemplate (const GridResampler& resampler, const Eigen::Matrix3Xd& mean_template,
                   const LandmarkSet& template_landmarks, const FaceRegionOptions& options = FaceRegionOptions ());

} // namespace mlwave
} // namespace pcl
