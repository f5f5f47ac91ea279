#include "shape_explorer.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_openings.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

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
ShapeExplorer::setFaces (std::vector<ExplorerFace> faces)
{
  const auto& c = model_->getCoefficients ();
  for (const ExplorerFace& face : faces)
    if (face.identity.rows () != c.identity_mean.rows () || face.identity.cols () != c.identity_mean.cols () ||
        face.expression.rows () != c.expression_mean.rows () || face.expression.cols () != c.expression_mean.cols ())
      throw InvalidInputError (face.name + ": weights of " + std::to_string (face.identity.rows ()) + " + " +
                               std::to_string (face.expression.rows ()) + " x " + std::to_string (face.identity.cols ()) +
                               " for a model of " + std::to_string (c.identity_mean.rows ()) + " + " +
                               std::to_string (c.expression_mean.rows ()) + " x " +
                               std::to_string (c.identity_mean.cols ()) + " (a fit of another model?)");
  faces_ = std::move (faces);
  identity_component_ = expression_component_ = 0;
  identity_t_ = expression_t_ = 0.0;
  identity_blend_ = expression_blend_ = Eigen::VectorXd::Zero (static_cast<Eigen::Index> (faces_.size ()));
  update ();
}

bool
ShapeExplorer::randomFace (unsigned seed)
{
  if (faces_.empty ())
    return false;
  std::mt19937 random (seed);
  std::exponential_distribution<double> exponential (1.0);  // normalised: uniform on the simplex
  const Eigen::Index n = static_cast<Eigen::Index> (faces_.size ());
  for (Eigen::Index i = 0; i < n; ++i)
    identity_blend_[i] = exponential (random);
  identity_blend_ /= identity_blend_.sum ();
  expression_blend_.setZero ();
  expression_blend_[std::uniform_int_distribution<Eigen::Index> (0, n - 1) (random)] = 1.0;
  identity_t_ = expression_t_ = std::numeric_limits<double>::quiet_NaN ();  // a blend, not one direction
  update ();
  return true;
}

Eigen::MatrixXd
ShapeExplorer::blended (const Eigen::VectorXd& blend, bool identity) const
{
  const auto& c = model_->getCoefficients ();
  const Eigen::MatrixXd& mean = identity ? c.identity_mean : c.expression_mean;
  Eigen::MatrixXd weights = mean;
  for (std::size_t i = 0; i < faces_.size (); ++i)
    if (blend[static_cast<Eigen::Index> (i)] != 0.0)
      weights += blend[static_cast<Eigen::Index> (i)] * ((identity ? faces_[i].identity : faces_[i].expression) - mean);
  return weights;
}

void
ShapeExplorer::setIdentity (int component, double t)
{
  const bool faces = !faces_.empty ();
  checkComponent (faces ? "identity face" : "identity", component,
                  faces ? static_cast<int> (faces_.size ()) : model_->identityRank (), t);
  identity_component_ = component;
  identity_t_ = faces ? std::clamp (t, -kMaxFaceT, kMaxFaceT) : std::clamp (t, -kMaxT, kMaxT);
  if (faces) {
    identity_blend_.setZero ();
    identity_blend_[component] = identity_t_;
  }
  update ();
}

void
ShapeExplorer::setExpression (int component, double t)
{
  const bool faces = !faces_.empty ();
  checkComponent (faces ? "expression face" : "expression", component,
                  faces ? static_cast<int> (faces_.size ()) : model_->expressionRank (), t);
  expression_component_ = component;
  expression_t_ = faces ? std::clamp (t, -kMaxFaceT, kMaxFaceT) : std::clamp (t, -kMaxT, kMaxT);
  if (faces) {
    expression_blend_.setZero ();
    expression_blend_[component] = expression_t_;
  }
  update ();
}

Eigen::MatrixXd
ShapeExplorer::identityWeights () const
{
  if (!faces_.empty ())
    return blended (identity_blend_, true);
  const auto& c = model_->getCoefficients ();
  return weightsAlong (c.identity_mean, c.identity_stddev, identity_component_, identity_t_);
}

Eigen::MatrixXd
ShapeExplorer::expressionWeights () const
{
  if (!faces_.empty ())
    return blended (expression_blend_, false);
  const auto& c = model_->getCoefficients ();
  return weightsAlong (c.expression_mean, c.expression_stddev, expression_component_, expression_t_);
}

std::string
ShapeExplorer::directionName (bool identity) const
{
  const int component = identity ? identity_component_ : expression_component_;
  const double t = identity ? identity_t_ : expression_t_;
  const char* what = identity ? "identity" : "expression";
  char line[160];
  if (faces_.empty ()) {
    std::snprintf (line, sizeof (line), "%s component %d: %+.1f sd (each coefficient's own)", what, component + 1, t);
    return line;
  }
  const Eigen::VectorXd& blend = identity ? identity_blend_ : expression_blend_;
  if (std::isnan (t)) {  // a random blend
    std::string text = std::string (what) + ":";
    for (std::size_t i = 0; i < faces_.size (); ++i)
      if (blend[static_cast<Eigen::Index> (i)] > 0.005) {
        std::snprintf (line, sizeof (line), " %.2f %s", blend[static_cast<Eigen::Index> (i)], faces_[i].name.c_str ());
        text += line;
      }
    return text;
  }
  std::snprintf (line, sizeof (line), "%s towards %s: %+.2f (1: that face's)", what,
                 faces_[static_cast<std::size_t> (component)].name.c_str (), t);
  return line;
}

void
ShapeExplorer::update ()
{
  const Eigen::Matrix3Xd geometry = model_->synthesise (identityWeights (), expressionWeights ());
  const FaceTemplate& face = model_->getFaceTemplate ();
  Scene scene;
  scene.fit = outputMesh (face, geometry, HoleMode::Keep);
  scene.fit_scalars = (geometry - mean_geometry_).colwise ().norm ().transpose ();
  const double largest = scene.fit_scalars.size () ? scene.fit_scalars.maxCoeff () : 0.0;
  // Colour only where it says something: the unchanged part (all of the mean face) and the filled vertices grey.
  for (Eigen::Index v = 0; v < scene.fit_scalars.size (); ++v)
    if (scene.fit_scalars[v] < kUnchangedMm || face.isMasked (v))
      scene.fit_scalars[v] = std::numeric_limits<double>::quiet_NaN ();
  scene.scalar_name = "distance from the mean face";
  scene.histogram_vertices = measuredVertices (scene.fit);
  scene.fit_landmarks = face.landmarkPositions (geometry);
  char line[160];
  std::snprintf (line, sizeof (line), "model: %s (ranks %d x %d)%s", name_.c_str (), model_->identityRank (),
                 model_->expressionRank (),
                 faces_.empty () ? "" : (", directions: " + std::to_string (faces_.size ()) + " faces").c_str ());
  scene.caption.push_back (line);
  scene.caption.push_back (directionName (true));
  scene.caption.push_back (directionName (false));
  std::snprintf (line, sizeof (line), "colour: distance from the mean face, up to %.1f mm (grey: under %.1f mm)",
                 largest, kUnchangedMm);
  scene.caption.push_back (line);
  scene_ = std::move (scene);
}

std::vector<KeyBinding>
ShapeExplorer::keyBindings () const
{
  if (!faces_.empty ())
    return {{"j J", "identity towards the next or previous face"},
            {"k K", "expression towards the next or previous face"},
            {"i I", "identity +0.25 or -0.25 of the way (1: the face's)"},
            {"e E", "expression +0.25 or -0.25 of the way"},
            {"n", "a random face: a blend of the faces' identities, one face's expression"},
            {"0", "back to the mean face"},
            {"sliders", "identity (left) and expression (right) offset"}};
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
  const bool faces = !faces_.empty ();
  const int m2 = faces ? static_cast<int> (faces_.size ()) : model_->identityRank ();
  const int m3 = faces ? static_cast<int> (faces_.size ()) : model_->expressionRank ();
  const double step = faces ? 0.25 : kKeyStep;
  // After a random face the offsets are a blend: keys start again from the mean along one face.
  const double t2 = std::isnan (identity_t_) ? 0.0 : identity_t_, t3 = std::isnan (expression_t_) ? 0.0 : expression_t_;
  if (key == "n")
    return randomFace (random_draws_++);
  if (key == "j")
    setIdentity ((identity_component_ + 1) % m2, t2);
  else if (key == "J")
    setIdentity ((identity_component_ + m2 - 1) % m2, t2);
  else if (key == "k")
    setExpression ((expression_component_ + 1) % m3, t3);
  else if (key == "K")
    setExpression ((expression_component_ + m3 - 1) % m3, t3);
  else if (key == "i")
    setIdentity (identity_component_, t2 + step);
  else if (key == "I")
    setIdentity (identity_component_, t2 - step);
  else if (key == "e")
    setExpression (expression_component_, t3 + step);
  else if (key == "E")
    setExpression (expression_component_, t3 - step);
  else if (key == "0") {
    identity_t_ = expression_t_ = 0.0;
    if (faces)
      identity_blend_.setZero (), expression_blend_.setZero ();
    update ();
  }
  else
    return false;
  return true;
}

std::vector<SliderSpec>
ShapeExplorer::sliders () const
{
  if (!faces_.empty ())
    return {{"identity: " + faces_[static_cast<std::size_t> (identity_component_)].name, -kMaxFaceT, kMaxFaceT,
             std::isnan (identity_t_) ? 0.0 : identity_t_},
            {"expression: " + faces_[static_cast<std::size_t> (expression_component_)].name, -kMaxFaceT, kMaxFaceT,
             std::isnan (expression_t_) ? 0.0 : expression_t_}};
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
