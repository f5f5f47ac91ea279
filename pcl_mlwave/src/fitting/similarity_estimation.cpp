#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/similarity_estimation.h>

#include <Eigen/LU>
#include <Eigen/SVD>

#include <cmath>
#include <unordered_map>

namespace pcl {
namespace mlwave {

namespace {
/** Second over first singular value of the centred, weighted scatter of \a points: 0 for collinear points. */
double
planarity (const Eigen::Matrix3Xd& centred, const Eigen::VectorXd& weights)
{
  const Eigen::Matrix3d scatter = centred * weights.asDiagonal () * centred.transpose ();
  const Eigen::Vector3d singular = Eigen::JacobiSVD<Eigen::Matrix3d> (scatter).singularValues ();
  return singular[0] > 0.0 ? singular[1] / singular[0] : 0.0;
}

SimilarityFit
estimateTransform (const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target, const Eigen::VectorXd& weights,
                   bool with_scale)
{
  const Eigen::Index n = source.cols ();
  if (target.cols () != n)
    throw InvalidInputError ("similarity estimation: " + std::to_string (n) + " source points but " +
                             std::to_string (target.cols ()) + " target points");
  if (weights.size () != 0 && weights.size () != n)
    throw InvalidInputError ("similarity estimation: " + std::to_string (weights.size ()) + " weights for " +
                             std::to_string (n) + " pairs");
  if (!source.allFinite () || !target.allFinite () || !weights.allFinite ())
    throw InvalidInputError ("similarity estimation: non-finite point or weight");
  const Eigen::VectorXd w = weights.size () == 0 ? Eigen::VectorXd::Ones (n) : weights;
  if (n > 0 && w.minCoeff () < 0.0)
    throw InvalidInputError ("similarity estimation: negative weight");
  SimilarityFit fit;
  fit.num_pairs = static_cast<std::size_t> ((w.array () > 0.0).count ());
  if (fit.num_pairs < 3)
    throw InvalidInputError ("similarity estimation needs at least 3 pairs with positive weight, got " +
                             std::to_string (fit.num_pairs));
  const double total = w.sum ();
  const Eigen::Vector3d source_centroid = source * w / total, target_centroid = target * w / total;
  const Eigen::Matrix3Xd x = source.colwise () - source_centroid, y = target.colwise () - target_centroid;
  if (planarity (x, w) < SimilarityEstimation::kCollinearityTolerance ||
      planarity (y, w) < SimilarityEstimation::kCollinearityTolerance)
    throw InvalidInputError ("similarity estimation: the points are collinear, the rotation is undetermined");

  const Eigen::Matrix3d covariance = y * w.asDiagonal () * x.transpose () / total;
  const double source_variance = (x.colwise ().squaredNorm ().transpose ().array () * w.array ()).sum () / total;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd (covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = Eigen::Vector3d::Ones ();
  if (svd.matrixU ().determinant () * svd.matrixV ().determinant () < 0.0)
    s[2] = -1.0;  // the best orthogonal map is a reflection: take the best rotation instead
  fit.transform.rotation = svd.matrixU () * s.asDiagonal () * svd.matrixV ().transpose ();
  fit.transform.scale = with_scale ? svd.singularValues ().dot (s) / source_variance : 1.0;
  fit.transform.translation = target_centroid - fit.transform.scale * (fit.transform.rotation * source_centroid);
  const Eigen::VectorXd squared = (fit.transform.apply (source) - target).colwise ().squaredNorm ().transpose ();
  fit.rms_error = std::sqrt (squared.dot (w) / total);
  return fit;
}
} // namespace

SimilarityFit
SimilarityEstimation::estimate (const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                                const Eigen::VectorXd& weights)
{
  return estimateTransform (source, target, weights, true);
}

SimilarityFit
SimilarityEstimation::estimateRigid (const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                                     const Eigen::VectorXd& weights)
{
  return estimateTransform (source, target, weights, false);
}

namespace {
/** The positions of the landmarks of \a source that \a target names too, and theirs, column by column. */
std::pair<Eigen::Matrix3Xd, Eigen::Matrix3Xd>
pairedByName (const LandmarkSet& source, const LandmarkSet& target)
{
  std::vector<Eigen::Vector3d> from, to;
  for (const Landmark& landmark : source)
    if (const Landmark* other = target.find (landmark.name)) {
      from.push_back (landmark.position);
      to.push_back (other->position);
    }
  Eigen::Matrix3Xd x (3, static_cast<Eigen::Index> (from.size ())), y (3, x.cols ());
  for (std::size_t i = 0; i < from.size (); ++i) {
    x.col (static_cast<Eigen::Index> (i)) = from[i];
    y.col (static_cast<Eigen::Index> (i)) = to[i];
  }
  return {std::move (x), std::move (y)};
}
} // namespace

SimilarityFit
SimilarityEstimation::estimate (const LandmarkSet& source, const LandmarkSet& target)
{
  const auto [x, y] = pairedByName (source, target);
  return estimate (x, y);
}

SimilarityFit
SimilarityEstimation::estimateRigid (const LandmarkSet& source, const LandmarkSet& target)
{
  const auto [x, y] = pairedByName (source, target);
  return estimateRigid (x, y);
}

const LabelSwapTable&
bosphorusLeftRightSwaps ()
{
  static const LabelSwapTable table {
    {"Outer left eyebrow", "Outer right eyebrow"},
    {"Middle left eyebrow", "Middle right eyebrow"},
    {"Inner left eyebrow", "Inner right eyebrow"},
    {"Outer left eye corner", "Outer right eye corner"},
    {"Inner left eye corner", "Inner right eye corner"},
    {"Nose saddle left", "Nose saddle right"},
    {"Left nose peak", "Right nose peak"},
    {"Left mouth corner", "Right mouth corner"},
  };
  return table;
}

const LabelSwapTable&
templateLeftRightSwaps ()
{
  static const LabelSwapTable table {
    {"eyebrow_left_outer", "eyebrow_right_outer"},
    {"eyebrow_left_middle", "eyebrow_right_middle"},
    {"eyebrow_left_inner", "eyebrow_right_inner"},
    {"eye_left_outer_corner", "eye_right_outer_corner"},
    {"eye_left_inner_corner", "eye_right_inner_corner"},
    {"nose_saddle_left", "nose_saddle_right"},
    {"nose_peak_left", "nose_peak_right"},
    {"mouth_left_corner", "mouth_right_corner"},
  };
  return table;
}

namespace {
std::unordered_map<std::string, std::string>
partnerMap (const LabelSwapTable& swaps)
{
  std::unordered_map<std::string, std::string> partner;
  for (const auto& [a, b] : swaps) {
    if (a == b || !partner.emplace (a, b).second || !partner.emplace (b, a).second)
      throw InvalidInputError ("label swap table: '" + a + "' <-> '" + b + "' repeats a name or pairs a name with itself");
  }
  return partner;
}
} // namespace

LandmarkSet
swapLabels (const LandmarkSet& landmarks, const LabelSwapTable& swaps)
{
  const auto partner = partnerMap (swaps);
  LandmarkSet result;
  result.setUnit (landmarks.getUnit ());
  for (const Landmark& landmark : landmarks) {
    const auto it = partner.find (landmark.name);
    result.add (it == partner.end () ? landmark.name : it->second, landmark.position, landmark.vertex_index);
  }
  return result;
}

MirroredLabellingResult
detectMirroredLabelling (const LandmarkSet& model, const LandmarkSet& data, const LabelSwapTable& swaps,
                         double rms_ratio)
{
  MirroredLabellingResult result;
  const LandmarkSet swapped = swapLabels (data, swaps);
  auto common = [&model] (const LandmarkSet& other) {
    std::size_t count = 0;
    for (const Landmark& landmark : model)
      count += other.contains (landmark.name) ? 1 : 0;
    return count;
  };
  bool any_pair = false;
  for (const auto& [a, b] : swaps)
    any_pair = any_pair || (model.contains (a) && data.contains (b)) || (model.contains (b) && data.contains (a));
  if (!any_pair || common (data) < 4 || common (swapped) < 4)
    return result;
  try {
    result.as_given = SimilarityEstimation::estimate (model, data);
    result.swapped = SimilarityEstimation::estimate (model, swapped);
  }
  catch (const InvalidInputError&) {
    return result;  // collinear sets: no verdict
  }
  result.determined = true;
  result.mirrored = result.as_given.rms_error > rms_ratio * result.swapped.rms_error;
  return result;
}

} // namespace mlwave
} // namespace pcl
