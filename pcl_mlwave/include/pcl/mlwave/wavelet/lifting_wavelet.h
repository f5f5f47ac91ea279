#pragma once

#include <pcl/mlwave/wavelet/lifting_step.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy.h>
#include <pcl/mlwave/wavelet/wavelet_basis.h>

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief A vertex of a level whose cubic vertex rule departs from Catmull-Clark (see LiftingWavelet). */
struct VertexRuleDeviation
{
  int level = 0;   ///< the fine level whose even vertex is computed differently
  int vertex = 0;  ///< its index (nested numbering)
};

/** \brief The subdivision-surface wavelet transform D of the paper (Bertram et al. 2004 style
  * lifting over a SubdivisionHierarchy), with its exact inverse D^-1.
  *
  * Data layout: rows are finest-level vertices, columns independent signals (x, y, z of many
  * shapes: column 3s+k is coordinate k of shape s). Coefficients use the same layout, rows in the
  * hierarchy's coefficient order (level-0 vertices, then each level's odd vertices; equal to the
  * finest vertex index), so the transform runs in place, level by level, in O(rows * columns).
  *
  * Per level l -> l+1, synthesis runs these lifting steps (analysis runs their inverses in reverse):
  *  1. undo update: every coarse vertex gives back the share of nearby details it absorbed;
  *  2. face predict: face child += mean of the parent face's corners;
  *  3. edge predict: edge child += mean of its endpoints (Linear), or Catmull-Clark's
  *     (v1 + v2 + F1 + F2) / 4, midpoint on boundary edges (Cubic);
  *  4. Cubic only: the even vertices get Catmull-Clark's vertex rule written as a lifting step
  *     from the new face and edge points, v' = ((n-3)/n) v + 4/n^2 sum E - 1/n^2 sum F
  *     (boundary: v/2 + (E_prev + E_next)/4; corner: v). Interior valence-3 vertices, where
  *     (n-3)/n = 0, use the equivalent rule v' = v/3 + (1/9) sum v_j + (1/9) sum F with the
  *     neighbours' old values, ordered so that every step stays invertible.
  * With all details zero, Cubic synthesis equals OpenSubdiv's Catmull-Clark refinement except at
  * the vertices listed by catmullClarkDeviations() (one per closed component in which every
  * vertex has valence 3, such as a quad cube, where Catmull-Clark itself is not injective).
  * Update (both bases): every lifted wavelet integrates to zero, so analysis preserves the
  * integral of the surface: sum_v I_v c_v over level-0 coefficients equals the sum of the finest
  * vertex values (I = scalingIntegrals(0)). Linear splits each detail's integral evenly over its
  * parents (c_v = v + 1/8 per edge detail + 1/16 per face detail on a regular interior).
  * Cubic needs more for a lowpass, because inverting Catmull-Clark's vertex rule sharpens (x4
  * per level): each cubic wavelet is made the smallest (lumped L2) function of its form within
  * cubicUpdateRings() face rings of its parents, i.e. as orthogonal to the nearby coarse
  * scaling functions as local support allows, which keeps analysis bounded across levels.
  * The steps and weights are documented in docs/ARCHITECTURE.md (section "Hierarchy and wavelet").
  */
class LiftingWavelet
{
public:
  using Ptr = std::shared_ptr<LiftingWavelet>;
  using ConstPtr = std::shared_ptr<const LiftingWavelet>;

  /** \brief Face rings around a detail's parents over which the Cubic update spreads it. */
  static constexpr int kDefaultCubicUpdateRings = 2;
  static constexpr int kMaxCubicUpdateRings = 4;

  /** \brief Builds the lifting steps of every level (O(vertices)); throws InvalidInputError for
    * a null hierarchy or \a cubic_update_rings outside [0, kMaxCubicUpdateRings] (ignored for
    * Linear). */
  explicit LiftingWavelet (SubdivisionHierarchy::ConstPtr hierarchy, WaveletBasis basis = WaveletBasis::Linear,
                           int cubic_update_rings = kDefaultCubicUpdateRings);

  const SubdivisionHierarchy& hierarchy () const { return *hierarchy_; }
  const SubdivisionHierarchy::ConstPtr& hierarchyPtr () const { return hierarchy_; }
  WaveletBasis basis () const { return basis_; }
  /** \brief Neighbourhood radius of the Cubic update (see the class comment). */
  int cubicUpdateRings () const { return cubic_update_rings_; }
  /** \brief Rows of the data and coefficient matrices: finest vertices = coefficients. */
  int numRows () const { return hierarchy_->numFinestVertices (); }

  /** \brief D: finest vertex data -> coefficients (rows in coefficient order). */
  Eigen::MatrixXd analyse (const Eigen::MatrixXd& vertices) const;
  /** \brief D^-1: coefficients -> finest vertex data. */
  Eigen::MatrixXd synthesise (const Eigen::MatrixXd& coefficients) const;
  /** \brief D in place; throws InvalidInputError unless data.rows() == numRows(). */
  void analyseInPlace (Eigen::Ref<Eigen::MatrixXd> data) const;
  /** \brief D^-1 in place; throws InvalidInputError unless data.rows() == numRows(). */
  void synthesiseInPlace (Eigen::Ref<Eigen::MatrixXd> data) const;

  /** \brief Synthesis restricted to levels 0..\a level: the first numVertices(level) rows of
    * \a data (coefficients of those levels) become the vertex data of that level. */
  void synthesiseToLevelInPlace (Eigen::Ref<Eigen::MatrixXd> data, int level) const;

  /** \brief Lifting steps from level \a coarse_level to the next, in synthesis order. */
  const std::vector<LiftingStep>& steps (int coarse_level) const;
  /** \brief Integral (sum over finest vertices) of each scaling function of level \a level:
    * the weights whose weighted sum of coefficients analysis preserves. */
  const Eigen::VectorXd& scalingIntegrals (int level) const;
  /** \brief Even vertices whose Cubic rule differs from Catmull-Clark; always empty for Linear. */
  const std::vector<VertexRuleDeviation>& catmullClarkDeviations () const { return deviations_; }

private:
  void checkRows (Eigen::Index rows, const char* what) const;

  SubdivisionHierarchy::ConstPtr hierarchy_;
  WaveletBasis basis_;
  int cubic_update_rings_;
  std::vector<std::vector<LiftingStep>> steps_;  // per coarse level, synthesis order
  std::vector<Eigen::VectorXd> integrals_;       // per level
  std::vector<VertexRuleDeviation> deviations_;
};

} // namespace mlwave
} // namespace pcl
