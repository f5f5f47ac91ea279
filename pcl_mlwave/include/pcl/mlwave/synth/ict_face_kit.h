#pragma once

#include <pcl/mlwave/common/mesh.h>

#include <Eigen/Core>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The ICT-FaceKit light model (MIT licence), restricted to a region and converted to mm.
  *
  * Identity mode k is identityNNN - neutral; the modes are PCA modes of light-stage scans pre-scaled by
  * their standard deviation, so coefficients are sampled from N(0, 1). Expression shapes are ARKit-named
  * deltas (shape - neutral), generic for every identity. Files may be plain .obj or gzip .obj.gz.
  */
class IctFaceKit
{
public:
  using Ptr = std::shared_ptr<IctFaceKit>;
  using ConstPtr = std::shared_ptr<const IctFaceKit>;

  struct Options
  {
    /** Vertices [0, region_vertices) and polygons [0, region_polygons) are kept: ICT's "Face" region. */
    int region_vertices = 9409;
    int region_polygons = 9230;
    /** How many identity modes to load (at most 100). */
    int identity_modes = 100;
    /** Expression shapes to load; empty = every shape named in vertex_indices.json's list of 53 plus the
      * four extra shapes (cheekRaiser_L/R, PupilDilate_L/R) when present. */
    std::vector<std::string> expressions;
  };

  /** \brief Loads from \a root (the ICT-FaceKit checkout, holding FaceXModel/). Throws FileError. */
  static IctFaceKit load (const std::string& root, const Options& options);
  static IctFaceKit load (const std::string& root) { return load (root, Options ()); }

  /** \brief The neutral face region (polygons as in ICT, quads), in mm. */
  const Mesh& getNeutral () const { return neutral_; }

  int numIdentityModes () const { return static_cast<int> (identity_modes_.size ()); }
  /** \brief Identity mode k (3 x region vertices, mm). */
  const Eigen::Matrix3Xd& getIdentityMode (int k) const { return identity_modes_.at (static_cast<std::size_t> (k)); }

  /** \brief neutral + sum_k coefficients[k] * mode_k (only the first coefficients.size() modes). */
  Eigen::Matrix3Xd identityShape (const Eigen::Ref<const Eigen::VectorXd>& coefficients) const;

  std::vector<std::string> expressionNames () const;
  bool hasExpression (const std::string& name) const { return expression_deltas_.count (name) > 0; }
  /** \brief The delta of expression shape \a name (3 x region vertices, mm); throws InvalidInputError if unknown. */
  const Eigen::Matrix3Xd& getExpressionDelta (const std::string& name) const;

private:
  Mesh neutral_;
  std::vector<Eigen::Matrix3Xd> identity_modes_;
  std::map<std::string, Eigen::Matrix3Xd> expression_deltas_;
};

} // namespace mlwave
} // namespace pcl
