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

/** \brief Shows synthesise (w2, w3) of a multilinear wavelet model with every coefficient's weights at
  * w2 = identity_mean + t2 * identity_stddev * e_j2 and w3 = expression_mean + t3 * expression_stddev * e_j3.
  * Identity (j2, t2) and expression (j3, t3) are set apart: changing one never touches the other's weights.
  * The face is coloured by its distance from the mean face (t2 = t3 = 0); t is clamped to [-3, 3] (in
  * standard deviations). Components are numbered from 1 for users and from 0 here. */
class ShapeExplorer : public SceneSource
{
public:
  static constexpr double kMaxT = 3.0;
  static constexpr double kKeyStep = 0.5;
  /** \brief The colour range that suits it (mm): component offsets of 3 sd move the default model's face
    * 4-22 mm (95th percentiles). */
  static constexpr double kSuggestedRangeMax = 15.0;

  /** \brief \a name labels the caption (the model file). */
  ShapeExplorer (std::shared_ptr<const MultilinearWaveletModel> model, std::string name);
  ~ShapeExplorer () override;

  /** \brief Sets the identity component (0-based) and its offset t; throws InvalidInputError for a component
    * outside [0, identity rank) or a t that is not finite. */
  void setIdentity (int component, double t);
  void setExpression (int component, double t);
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

  std::shared_ptr<const MultilinearWaveletModel> model_;
  std::string name_;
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
