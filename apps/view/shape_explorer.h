#pragma once
// The shape-space explorer: the model's mean face, moved along one identity and one expression component.

#include "scene_source.h"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

class MultilinearWaveletModel;

namespace view {

/** \brief The per-coefficient weights of one face (a fit's BASE.weights.txt): the ends of the explorer's face
  * directions. */
struct ExplorerFace
{
  std::string name;
  Eigen::MatrixXd identity;    ///< m2 x n
  Eigen::MatrixXd expression;  ///< m3 x n
};

/** \brief Shows synthesise (w2, w3) of a multilinear wavelet model.
  *
  * Without faces, every coefficient's weights move along its own component: w2 = identity_mean + t2 *
  * identity_stddev * e_j2 (t in standard deviations, clamped to [-3, 3]); since each coefficient has its own basis
  * this is not a face direction. With faces (setFaces), the directions are faces: identity "component" j is face
  * j, w2 = identity_mean + t2 * (w2_j - identity_mean), so t2 = 1 is that face's identity, 0 the mean and 2 its
  * caricature (t clamped to [-kMaxFaceT, kMaxFaceT]); expression likewise. The model is linear in each of w2 and
  * w3, so every point on such a line is a blend of real faces. randomFace draws a convex blend of the faces'
  * identities and one face's expression. Identity and expression are set apart: changing one never touches the
  * other's weights. The face is the output mesh (openings kept, face_openings.h), grey where it is within
  * kUnchangedMm of the mean face or filled, and coloured by its distance from the mean face elsewhere.
  * Components are numbered from 1 for users and from 0 here. */
class ShapeExplorer : public SceneSource
{
public:
  static constexpr double kMaxT = 3.0;
  static constexpr double kKeyStep = 0.5;
  /** \brief The colour range that suits it (mm): component offsets of 3 sd move the default model's face
    * 4-22 mm (95th percentiles). */
  static constexpr double kSuggestedRangeMax = 15.0;
  static constexpr double kMaxFaceT = 2.0;
  /** Closer than this to the mean face (mm), a vertex carries no information: drawn grey. */
  static constexpr double kUnchangedMm = 0.1;

  /** \brief \a name labels the caption (the model file). */
  ShapeExplorer (std::shared_ptr<const MultilinearWaveletModel> model, std::string name);
  ~ShapeExplorer () override;

  /** \brief Sets the identity component (0-based) and its offset t; throws InvalidInputError for a component
    * outside [0, identity rank) or a t that is not finite. */
  void setIdentity (int component, double t);
  void setExpression (int component, double t);
  /** \brief Makes the directions faces (see the class); throws InvalidInputError naming a face whose weights do not
    * fit the model. An empty list goes back to components. Offsets go back to the mean face. */
  void setFaces (std::vector<ExplorerFace> faces);
  bool faceDirections () const { return !faces_.empty (); }
  /** \brief A random plausible face (faces only; false without): identity a convex blend of every face's (weights
    * uniform on the simplex), expression one face's; the same \a seed gives the same face. */
  bool randomFace (unsigned seed);
  int identityComponent () const { return identity_component_; }
  double identityT () const { return identity_t_; }
  int expressionComponent () const { return expression_component_; }
  double expressionT () const { return expression_t_; }

  /** \brief The per-coefficient weights now shown (m2 x n, m3 x n). */
  Eigen::MatrixXd identityWeights () const;
  Eigen::MatrixXd expressionWeights () const;

  const Scene& scene () const override { return scene_; }
  std::vector<KeyBinding> keyBindings () const override;
  bool handleKey (const std::string& keysym) override;
  std::vector<SliderSpec> sliders () const override;
  bool setSlider (std::size_t index, double value) override;

private:
  void update ();

  /** mean + sum_i blend_i (face_i - mean) over the faces' weights (\a identity: their identities). */
  Eigen::MatrixXd blended (const Eigen::VectorXd& blend, bool identity) const;
  std::string directionName (bool identity) const;

  std::shared_ptr<const MultilinearWaveletModel> model_;
  std::string name_;
  std::vector<ExplorerFace> faces_;
  /** With faces: the blend of the faces' identities and expressions now shown (t * e_j after a key or slider). */
  Eigen::VectorXd identity_blend_, expression_blend_;
  unsigned random_draws_ = 0;
  Eigen::Matrix3Xd mean_geometry_;
  int identity_component_ = 0;
  double identity_t_ = 0.0;
  int expression_component_ = 0;
  double expression_t_ = 0.0;
  Scene scene_;
};

} // namespace view
} // namespace mlwave
} // namespace pcl
