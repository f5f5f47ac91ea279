#include "shape_explorer.h"

#include <pcl/mlwave/exceptions.h>
#include <pcl/mlwave/multilinear_wavelet_model.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pcl {
namespace mlwave {
namespace view {

namespace {

/** mean + t * stddev along component j, for every coefficient (columns). */
Eigen::MatrixXd
weightsAlong (const Eigen::MatrixXd& mean, const Eigen::MatrixXd& stddev, int component, double t)
{
  Eigen::MatrixXd weights = mean;
  weights.row (component) += t * stddev.row (component);
  return weights;
}

void
checkComponent (const char* mode, int component, int rank, double t)
{
  if (component < 0 || component >= rank)
    throw InvalidInputError (std::string (mode) + " component " + std::to_string (component + 1) +
                             " is outside 1 .. " + std::to_string (rank) + " (the model's " + mode + " rank)");
  if (!std::isfinite (t))
    throw InvalidInputError (std::string (mode) + " offset must be a finite number of standard deviations");
}

} // namespace

ShapeExplorer::ShapeExplorer (std::shared_ptr<const MultilinearWaveletModel> model, std::string name)
  : model_ (std::move (model)), name_ (std::move (name))
{
  if (!model_ || model_->identityRank () < 1 || model_->expressionRank () < 1)
    throw InvalidInputError ("the shape-space explorer needs a model with identity and expression components");
  const auto& c = model_->getCoefficients ();
  mean_geometry_ = model_->synthesise (c.identity_mean, c.expression_mean);
  update ();
}

ShapeExplorer::~ShapeExplorer () = default;

void
ShapeExplorer::setIdentity (int component, double t)
{
  checkComponent ("identity", component, model_->identityRank (), t);
  identity_component_ = component;
  identity_t_ = std::clamp (t, -kMaxT, kMaxT);
  update ();
}

void
ShapeExplorer::setExpression (int component, double t)
{
  checkComponent ("expression", component, model_->expressionRank (), t);
  expression_component_ = component;
  expression_t_ = std::clamp (t, -kMaxT, kMaxT);
  update ();
}

Eigen::MatrixXd
ShapeExplorer::identityWeights () const
{
  const auto& c = model_->getCoefficients ();
  return weightsAlong (c.identity_mean, c.identity_stddev, identity_component_, identity_t_);
}

Eigen::MatrixXd
ShapeExplorer::expressionWeights () const
{
  const auto& c = model_->getCoefficients ();
  return weightsAlong (c.expression_mean, c.expression_stddev, expression_component_, expression_t_);
}

void
ShapeExplorer::update ()
{
  const Eigen::Matrix3Xd geometry = model_->synthesise (identityWeights (), expressionWeights ());
  const FaceTemplate& face = model_->getFaceTemplate ();
  Scene scene;
  scene.fit = face.mesh (geometry);
  scene.fit_scalars = (geometry - mean_geometry_).colwise ().norm ().transpose ();
  scene.scalar_name = "distance from the mean face";
  scene.fit_landmarks = face.landmarkPositions (geometry);
  char line[128];
  std::snprintf (line, sizeof (line), "model: %s (ranks %d x %d)", name_.c_str (), model_->identityRank (),
                 model_->expressionRank ());
  scene.caption.push_back (line);
  std::snprintf (line, sizeof (line), "identity component %d: %+.1f sd", identity_component_ + 1, identity_t_);
  scene.caption.push_back (line);
  std::snprintf (line, sizeof (line), "expression component %d: %+.1f sd", expression_component_ + 1, expression_t_);
  scene.caption.push_back (line);
  std::snprintf (line, sizeof (line), "colour: distance from the mean face, up to %.1f mm",
                 scene.fit_scalars.size () ? scene.fit_scalars.maxCoeff () : 0.0);
  scene.caption.push_back (line);
  scene_ = std::move (scene);
}

std::vector<KeyBinding>
ShapeExplorer::keyBindings () const
{
  return {{"j J", "next or previous identity component"},
          {"k K", "next or previous expression component"},
          {"i I", "identity +0.5 or -0.5 sd"},
          {"e E", "expression +0.5 or -0.5 sd"},
          {"0", "back to the mean face"},
          {"sliders", "identity (left) and expression (right) offset"}};
}

bool
ShapeExplorer::handleKey (const std::string& key)
{
  const int m2 = model_->identityRank (), m3 = model_->expressionRank ();
  if (key == "j")
    setIdentity ((identity_component_ + 1) % m2, identity_t_);
  else if (key == "J")
    setIdentity ((identity_component_ + m2 - 1) % m2, identity_t_);
  else if (key == "k")
    setExpression ((expression_component_ + 1) % m3, expression_t_);
  else if (key == "K")
    setExpression ((expression_component_ + m3 - 1) % m3, expression_t_);
  else if (key == "i")
    setIdentity (identity_component_, identity_t_ + kKeyStep);
  else if (key == "I")
    setIdentity (identity_component_, identity_t_ - kKeyStep);
  else if (key == "e")
    setExpression (expression_component_, expression_t_ + kKeyStep);
  else if (key == "E")
    setExpression (expression_component_, expression_t_ - kKeyStep);
  else if (key == "0") {
    identity_t_ = expression_t_ = 0.0;
    update ();
  }
  else
    return false;
  return true;
}

std::vector<SliderSpec>
ShapeExplorer::sliders () const
{
  return {{"identity " + std::to_string (identity_component_ + 1) + " (sd)", -kMaxT, kMaxT, identity_t_},
          {"expression " + std::to_string (expression_component_ + 1) + " (sd)", -kMaxT, kMaxT, expression_t_}};
}

bool
ShapeExplorer::setSlider (std::size_t index, double value)
{
  if (index == 0 && value != identity_t_)
    setIdentity (identity_component_, value);
  else if (index == 1 && value != expression_t_)
    setExpression (expression_component_, value);
  else
    return false;
  return true;
}

} // namespace view
} // namespace mlwave
} // namespace pcl
