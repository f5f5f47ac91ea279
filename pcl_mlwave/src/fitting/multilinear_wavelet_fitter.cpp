#include "../parallel_for.h"
#include "../stopwatch.h"
#include "bounded_solve.h"
#include "fit_landmarks.h"
#include "fit_schedule.h"
#include "fitting_support.h"
#include "bi_laplacian_smoothing_residual.h"
#include "coefficient_table.h"
#include "landmark_residual.h"
#include "point_to_plane_residual.h"
#include "projected_synthesis_patch.h"
#include "synthesised_point.h"
#include "temporal_residual.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/fitting/similarity_estimation.h>

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <unordered_map>

namespace pcl {
namespace mlwave {

namespace {

using detail::Clock;
using detail::secondsSince;

/** A coefficient range [begin, end) optimised by one problem. */
struct FreeRange
{
  int begin = 0;
  int end = 0;
  bool contains (int c) const { return c >= begin && c < end; }
};

/** A cost function with its parameter blocks, built off the solver thread. */
struct BuiltTerm
{
  std::unique_ptr<ceres::CostFunction> cost;
  std::vector<double*> blocks;
  ceres::LossFunction* loss = nullptr;  ///< owned by the run (shared by every surface term of a problem)
  bool patchable = false;               ///< cost is one ProjectedSynthesisCost, free to join a patch
};

struct BlockListHash
{
  std::size_t
  operator() (const std::vector<double*>& blocks) const
  {
    std::size_t h = blocks.size ();
    for (const double* block : blocks)
      h = h * 1000003u ^ std::hash<const double*> () (block);
    return h;
  }
};

/** \a terms with the same parameter blocks and no loss merged into one ProjectedSynthesisPatch each (a loss
  * acts per residual block, so terms under one stay alone); the energy is unchanged. Lone terms become patches
  * of one too: the patchable terms' points are descriptions, and only patches read the model's data. The patches
  * read their coefficients' values and derivatives from \a table, the problem's evaluation callback. */
std::vector<BuiltTerm>
mergeIntoPatches (const MultilinearWaveletModel& model, std::vector<BuiltTerm> terms,
                  const fitting_detail::CoefficientTable& table)
{
  // Groups in the order of their first term (not the map's, which follows heap addresses), so that a fit is
  // reproducible bit for bit from run to run (sharded batch runs and resumed sequences rely on it).
  std::unordered_map<std::vector<double*>, std::size_t, BlockListHash> group_of;
  std::vector<std::vector<std::size_t>> groups;
  std::vector<BuiltTerm> merged;
  std::vector<std::unique_ptr<fitting_detail::ProjectedSynthesisCost>> members;
  const auto patchOf = [&] (const std::vector<std::size_t>& indices) {
    members.clear ();
    for (std::size_t i : indices)
      members.emplace_back (static_cast<fitting_detail::ProjectedSynthesisCost*> (terms[i].cost.release ()));
    BuiltTerm patch;
    patch.cost = std::make_unique<fitting_detail::ProjectedSynthesisPatch> (model, members, &table);
    patch.blocks = std::move (terms[indices.front ()].blocks);
    patch.loss = terms[indices.front ()].loss;
    merged.push_back (std::move (patch));
  };
  for (std::size_t i = 0; i < terms.size (); ++i) {
    if (!terms[i].patchable)
      merged.push_back (std::move (terms[i]));
    else if (terms[i].loss)
      patchOf ({i});
    else {
      const auto [entry, added] = group_of.emplace (terms[i].blocks, groups.size ());
      if (added)
        groups.emplace_back ();
      groups[entry->second].push_back (i);
    }
  }
  for (const std::vector<std::size_t>& group : groups)
    patchOf (group);
  return merged;
}

/** The Ceres loss of the surface term for residuals scaled by sqrt (term_weight): rho (w r^2) = w rho_k (r^2)
  * needs the kernel's scale multiplied by sqrt (w). */
std::unique_ptr<ceres::LossFunction>
makeSurfaceLoss (SurfaceLoss loss, double scale_mm, double term_weight)
{
  const double scale = scale_mm * std::sqrt (term_weight);
  switch (loss) {
    case SurfaceLoss::None: return nullptr;
    case SurfaceLoss::Huber: return std::make_unique<ceres::HuberLoss> (scale);
    case SurfaceLoss::Cauchy: return std::make_unique<ceres::CauchyLoss> (scale);
  }
  return nullptr;
}

/** The dense sum sum_k weights[k] * values.col (coefficients[k]) of a term's contributions. */
Eigen::Vector3d
combination (const std::vector<CoefficientContribution>& contributions, const Eigen::Matrix3Xd& values)
{
  Eigen::Vector3d sum = Eigen::Vector3d::Zero ();
  for (const CoefficientContribution& entry : contributions)
    sum += entry.weight * values.col (entry.coefficient);
  return sum;
}

} // namespace

/** Stencil contributions of the smoothing term at every grid vertex (empty where the reference skips it, or until its
  * level is computed), and for each coefficient the vertices whose stencil it enters (the per-coefficient scheme's
  * index). */
struct MultilinearWaveletFitter::Precomputed
{
  std::vector<std::vector<CoefficientContribution>> stencils;
  std::vector<std::vector<int>> stencils_of_coefficient;
  std::vector<std::vector<int>> vertices_of_level;      ///< grid vertices by the level that introduces them
  std::unique_ptr<std::once_flag[]> level_once;         ///< one per level: its vertices' stencils computed
  std::once_flag index_once;
};

MultilinearWaveletFitter::MultilinearWaveletFitter (MultilinearWaveletModel::ConstPtr model)
: model_ (std::move (model))
{
  if (!model_)
    throw InvalidInputError ("multilinear wavelet fitter: no model");
  map_ = std::make_unique<const VertexCoefficientMap> (*model_);
  smoothing_ = std::make_unique<Precomputed> ();
  const SubdivisionHierarchy& hierarchy = model_->getHierarchy ();
  const std::vector<int>& to_hierarchy = model_->gridToHierarchy ();
  smoothing_->stencils.resize (to_hierarchy.size ());
  smoothing_->vertices_of_level.resize (static_cast<std::size_t> (hierarchy.numLevels ()));
  for (std::size_t g = 0; g < to_hierarchy.size (); ++g)
    smoothing_->vertices_of_level[static_cast<std::size_t> (hierarchy.coefficientLevel (to_hierarchy[g]))].push_back (
      static_cast<int> (g));
  smoothing_->level_once = std::make_unique<std::once_flag[]> (smoothing_->vertices_of_level.size ());
}

MultilinearWaveletFitter::~MultilinearWaveletFitter () = default;

void
MultilinearWaveletFitter::setOptions (const FittingOptions& options)
{
  options.validate ();
  options_ = options;
}

const MultilinearWaveletFitter::Precomputed&
MultilinearWaveletFitter::smoothingTerms (int up_to_level) const
{
  Precomputed& pre = *smoothing_;
  const int last = std::min (up_to_level, static_cast<int> (pre.vertices_of_level.size ()) - 1);
  const FaceTemplate& face = model_->getFaceTemplate ();
  const int n = model_->numCoefficients ();
  for (int level = 0; level <= last; ++level)
    std::call_once (pre.level_once[static_cast<std::size_t> (level)], [&] {
      const std::vector<int>& vertices = pre.vertices_of_level[static_cast<std::size_t> (level)];
      const int count = static_cast<int> (vertices.size ());
      // Dense accumulation per block of vertices: merging ~25 rows of ~90 contributions by sorting would
      // dominate; a scratch array indexed by coefficient touches each entry once.
      constexpr int kBlock = 512;
      detail::parallelFor<int> ((count + kBlock - 1) / kBlock, options_.threads, [&] (int block) {
        std::vector<double> sums (static_cast<std::size_t> (n), 0.0);
        std::vector<std::uint8_t> seen (static_cast<std::size_t> (n), 0);
        std::vector<int> touched;
        for (int i = block * kBlock; i < std::min (count, (block + 1) * kBlock); ++i) {
          const int g = vertices[static_cast<std::size_t> (i)];
          const std::vector<GridWeight> stencil = biLaplacianStencil (face, g);
          if (stencil.empty ())
            continue;
          touched.clear ();
          for (const GridWeight& gw : stencil) {
            const IndexSpan coefficients = map_->coefficients (gw.vertex);
            const double* weights = map_->weights (gw.vertex);
            for (std::size_t k = 0; k < coefficients.size (); ++k) {
              const auto c = static_cast<std::size_t> (coefficients[k]);
              if (!seen[c]) {
                seen[c] = 1;
                touched.push_back (coefficients[k]);
              }
              sums[c] += gw.weight * weights[k];
            }
          }
          std::sort (touched.begin (), touched.end ());
          double largest = 0.0;
          for (int c : touched)
            largest = std::max (largest, std::abs (sums[static_cast<std::size_t> (c)]));
          std::vector<CoefficientContribution>& out = pre.stencils[static_cast<std::size_t> (g)];
          out.clear ();  // a fill that threw is run again by call_once
          for (int c : touched) {
            const double w = sums[static_cast<std::size_t> (c)];
            if (std::abs (w) > 1e-12 * largest)  // affine parts cancel to rounding
              out.push_back ({c, w});
            sums[static_cast<std::size_t> (c)] = 0.0;
            seen[static_cast<std::size_t> (c)] = 0;
          }
        }
      });
    });
  return pre;
}

const MultilinearWaveletFitter::Precomputed&
MultilinearWaveletFitter::smoothingIndex () const
{
  Precomputed& pre = *smoothing_;
  smoothingTerms (static_cast<int> (pre.vertices_of_level.size ()) - 1);
  std::call_once (pre.index_once, [&] {
    pre.stencils_of_coefficient.resize (static_cast<std::size_t> (model_->numCoefficients ()));
    for (std::size_t g = 0; g < pre.stencils.size (); ++g)
      for (const CoefficientContribution& entry : pre.stencils[g])
        pre.stencils_of_coefficient[static_cast<std::size_t> (entry.coefficient)].push_back (static_cast<int> (g));
  });
  return pre;
}

LandmarkSet
MultilinearWaveletFitter::modelLandmarks (const Eigen::Matrix3Xd& model_shape, const LandmarkSet& landmarks) const
{
  const FaceTemplate& face = model_->getFaceTemplate ();
  LandmarkSet result;
  for (const Landmark& landmark : landmarks)
    if (const GridLandmark* grid = face.findLandmark (landmark.name))
      result.add (landmark.name, face.landmarkPosition (*grid, model_shape));
  return result;
}

LandmarkSet
MultilinearWaveletFitter::reportedLandmarks (const Eigen::Matrix3Xd& model_shape, const LandmarkSet& given) const
{
  return given.empty () ? model_->getFaceTemplate ().landmarkPositions (model_shape) : modelLandmarks (model_shape, given);
}

/** One fit: the state (weights, coefficient values, similarity, correspondences) and the schedule. */
class MultilinearWaveletFitter::Run
{
public:
  Run (const MultilinearWaveletFitter& fitter, const FittingTarget& target, const LandmarkSet& landmarks,
       const FittingStart& start)
  : fitter_ (fitter), model_ (*fitter.model_), face_ (model_.getFaceTemplate ()), options_ (fitter.options_),
    target_ (target), start_ (start)
  {
    const int n = model_.numCoefficients ();
    const MultilinearWaveletModel::Coefficients& k = model_.getCoefficients ();
    const Eigen::MatrixXd& identity = start.identity_weights.size () ? start.identity_weights : k.identity_mean;
    const Eigen::MatrixXd& expression = start.expression_weights.size () ? start.expression_weights : k.expression_mean;
    m2_ = model_.identityRank ();
    m3_ = model_.expressionRank ();
    if (identity.rows () != m2_ || identity.cols () != n || expression.rows () != m3_ || expression.cols () != n)
      throw InvalidInputError ("fit start: weights must be " + std::to_string (model_.identityRank ()) + " x " +
                               std::to_string (n) + " and " + std::to_string (model_.expressionRank ()) + " x " +
                               std::to_string (n));
    if (!identity.allFinite () || !expression.allFinite ())
      throw InvalidInputError ("fit start: weights contain NaN or Inf");
    weights_.resize (m2_ + m3_, n);
    weights_.topRows (m2_) = identity;
    weights_.bottomRows (m3_) = expression;
    // The box per weight component, in the joint [w2; w3] layout of the parameter blocks.
    box_mean_.resize (m2_ + m3_, n);
    box_mean_ << k.identity_mean, k.expression_mean;
    box_stddev_.resize (m2_ + m3_, n);
    box_stddev_ << k.identity_stddev, k.expression_stddev;
    for (int levels : start.vertex_sampling_levels_per_level)
      if (levels < -1)
        throw InvalidInputError ("fit start: vertex sampling levels must be >= -1 (every vertex), not " +
                                 std::to_string (levels));
    if (start.previous_shape.size () && start.previous_shape.cols () != face_.numVertices ())
      throw InvalidInputError ("fit start: the previous shape has " + std::to_string (start.previous_shape.cols ()) +
                               " vertices, the template " + std::to_string (face_.numVertices ()));
    values_.resize (3, n);
    for (int c = 0; c < n; ++c)
      updateValue (c);
    unmasked_ = static_cast<int> (face_.numUnmasked ());
    const SubdivisionHierarchy& hierarchy = model_.getHierarchy ();
    vertex_level_.resize (static_cast<std::size_t> (face_.numVertices ()));
    for (std::size_t g = 0; g < vertex_level_.size (); ++g)
      vertex_level_[g] = hierarchy.coefficientLevel (model_.gridToHierarchy ()[g]);
    prepareLandmarks (landmarks);
    surface_loss_ = makeSurfaceLoss (options_.surface_loss, options_.surface_loss_scale, 1.0);
    if (options_.temporal_term == TemporalTerm::Coefficients && start.previous_shape.size ())
      prepareCoefficientTemporalTerm ();
    if (start.pose_prior_weight > 0.0 && start.pose_prior)
      // The pull acts on the coarse grid (the vertices of levels 0-2): a pose is rigid, a few hundred points hold it.
      for (Eigen::Index g = 0; g < static_cast<Eigen::Index> (vertex_level_.size ()); ++g)
        if (vertex_level_[static_cast<std::size_t> (g)] <= kPosePriorLevel && !face_.isMasked (g))
          pose_prior_vertices_.push_back (g);
  }

  /** The previous shape in coefficient space (the wavelet analysis, exact) and each basis function's squared norm
    * over the unmasked vertices, for the coefficient form of the temporal term. */
  void
  prepareCoefficientTemporalTerm ()
  {
    const std::vector<int>& to_hierarchy = model_.gridToHierarchy ();
    Eigen::MatrixXd hierarchy_shape (model_.getWavelet ().numRows (), 3);
    for (std::size_t g = 0; g < to_hierarchy.size (); ++g)
      hierarchy_shape.row (to_hierarchy[g]) = start_.previous_shape.col (static_cast<Eigen::Index> (g)).transpose ();
    previous_values_ = model_.getWavelet ().analyse (hierarchy_shape).transpose ();
    const SynthesisBasis& basis = model_.getSynthesisBasis ();
    const std::vector<int>& grid_of = gridOfHierarchy ();
    temporal_norms_.setZero (basis.numCoefficients ());
    for (int c = 0; c < basis.numCoefficients (); ++c) {
      const int* support = basis.vertices ().data () + basis.offsets ()[static_cast<std::size_t> (c)];
      const double* weights = basis.supportWeights (c);
      for (std::size_t i = 0; i < basis.supportSize (c); ++i)
        if (!face_.isMasked (grid_of[static_cast<std::size_t> (support[i])]))
          temporal_norms_[c] += weights[i] * weights[i];
    }
  }

  FitResult
  execute ()
  {
    const auto start = Clock::now ();
    FittingOptions scheduled = options_;
    if (!start_.surface_passes.empty ())
      scheduled.surface_passes = start_.surface_passes;
    const std::vector<fitting_detail::ScheduledPass> schedule =
      fitting_detail::buildSchedule (scheduled, model_.getHierarchy ().numLevels (), start_.run_initialisation);
    reference_weights_ = weights_;
    bool surface_started = false;
    for (const fitting_detail::ScheduledPass& step : schedule) {
      if (step.stage == FittingStage::Initialisation)
        solveSimilarity ();
      else {
        if (!surface_started) {
          // The box of the surface stage widens to hold what initialisation reached.
          surface_started = true;
          finishInitialisation ();
          reference_weights_ = weights_;
        }
        const auto t = Clock::now ();
        const Eigen::Matrix3Xd model_shape = shape ();
        updateCorrespondences (model_shape, fitting_detail::FarDistances::Skipped, step.level);
        if (step.refine_pose) {
          const SimilarityTransform before = similarity_;
          // The nearest neighbours are searched again only when the pose step moved the face by more than a
          // fraction of the scans' point spacing (~1 mm): late passes move it by microns.
          if (refinePose (model_shape) && largestMotion (before, similarity_, model_shape) > kCorrespondenceRefreshMm)
            updateCorrespondences (model_shape, fitting_detail::FarDistances::Skipped, step.level);
        }
        report_.correspondence_seconds += secondsSince (t);
      }
      runPass (step.stage, step.level, step.pass);
    }
    if (!surface_started)
      finishInitialisation ();
    const auto t = Clock::now ();
    const Eigen::Matrix3Xd final_shape = shape ();
    updateCorrespondences (final_shape, fitting_detail::FarDistances::Measured);
    report_.correspondence_seconds += secondsSince (t);
    report_.landmarks_used = static_cast<int> (landmarks_.size ());
    report_.total_seconds = secondsSince (start);
    return fitting_detail::assembleFitResult (final_shape, similarity_, weights_.topRows (m2_), weights_.bottomRows (m3_),
                                              distances_, correspondence_, std::move (report_));
  }

private:
  /** The similarity from the landmarks on the initialised shape (once, when there was an initialisation). */
  void
  finishInitialisation ()
  {
    if (!start_.run_initialisation)
      return;
    solveSimilarity ();
    report_.similarity_landmark_rms = similarity_rms_;
  }

  /** A landmark term: the template landmark's coefficient combination and the data position. */
  struct LandmarkTerm
  {
    std::string name;
    std::vector<CoefficientContribution> contributions;
    Eigen::Vector3d target;
  };

  void
  updateValue (int c)
  {
    Eigen::Vector3d value;
    model_.evaluateCoefficient (c, weights_.col (c).head (m2_), weights_.col (c).tail (m3_), value);
    values_.col (c) = value;
  }

  /** The fitted shape (model frame, grid order), gathered per vertex on the fit's threads. */
  Eigen::Matrix3Xd
  shape () const
  {
    return fitter_.map_->synthesise (values_, options_.threads);
  }

  void
  prepareLandmarks (const LandmarkSet& given)
  {
    const bool need_landmarks = start_.run_initialisation || !start_.similarity;
    fitting_detail::CheckedLandmarks checked = fitting_detail::checkLandmarks (
      face_, target_, given, options_, need_landmarks ? options_.min_landmarks : 0,
      [&] (const LandmarkSet& data) { return fitter_.modelLandmarks (shape (), data); });
    for (std::string& warning : checked.warnings)
      report_.warnings.push_back (std::move (warning));
    report_.mirrored_landmarks_corrected = checked.mirrored;
    const LandmarkSet& data = checked.data;
    for (const Landmark& landmark : data) {
      const GridLandmark* grid = face_.findLandmark (landmark.name);
      landmarks_.push_back ({landmark.name, fitter_.map_->contributions (grid->weights), landmark.position});
    }
    if (start_.similarity)
      similarity_ = *start_.similarity;
    else
      solveSimilarity ();
  }

  /** The similarity model -> scan from the landmarks on the current shape (when there are enough). */
  void
  solveSimilarity ()
  {
    if (static_cast<int> (landmarks_.size ()) < 3)
      return;
    Eigen::Matrix3Xd source (3, static_cast<Eigen::Index> (landmarks_.size ()));
    Eigen::Matrix3Xd destination (3, source.cols ());
    for (std::size_t i = 0; i < landmarks_.size (); ++i) {
      source.col (static_cast<Eigen::Index> (i)) = combination (landmarks_[i].contributions, values_);
      destination.col (static_cast<Eigen::Index> (i)) = landmarks_[i].target;
    }
    const SimilarityFit fit = SimilarityEstimation::estimate (source, destination);
    similarity_ = fit.transform;
    similarity_rms_ = fit.rms_error;
  }

  double
  landmarkRms () const
  {
    if (landmarks_.empty ())
      return 0.0;
    double sum = 0.0;
    for (const LandmarkTerm& term : landmarks_)
      sum += (similarity_.apply (combination (term.contributions, values_)) - term.target).squaredNorm ();
    return std::sqrt (sum / static_cast<double> (landmarks_.size ()));
  }

  /** The pose step: the similarity refined from the current correspondences and the landmarks (true when it
    * moved). */
  bool
  refinePose (const Eigen::Matrix3Xd& model_shape)
  {
    Eigen::Matrix3Xd model_landmarks (3, static_cast<Eigen::Index> (landmarks_.size ()));
    Eigen::Matrix3Xd data_landmarks (3, model_landmarks.cols ());
    for (std::size_t i = 0; i < landmarks_.size (); ++i) {
      model_landmarks.col (static_cast<Eigen::Index> (i)) = combination (landmarks_[i].contributions, values_);
      data_landmarks.col (static_cast<Eigen::Index> (i)) = landmarks_[i].target;
    }
    fitting_detail::PosePrior prior;
    if (!pose_prior_vertices_.empty ()) {
      prior.reference = start_.pose_prior;
      prior.weight = start_.pose_prior_weight;
      prior.points = model_shape (Eigen::all, pose_prior_vertices_);
    }
    const SimilarityRefinementResult refined = fitting_detail::refineSurfaceSimilarity (
      similarity_, model_shape, correspondence_, target_, model_landmarks, data_landmarks, unmasked_, options_, prior);
    if (!refined.refined)
      return false;
    similarity_ = refined.transform;
    ++report_.similarity_refinements;
    return true;
  }

  /** Nearest neighbours of every unmasked fitted vertex; beyond tau (or failing the normal test of \a level, -1: the
    * final one): none. Only the final search (\a far Measured) measures the vertices beyond tau, for the result's
    * distances. */
  void
  updateCorrespondences (const Eigen::Matrix3Xd& model_shape,
                         fitting_detail::FarDistances far = fitting_detail::FarDistances::Skipped, int level = -1)
  {
    // The previous search's nearest points bound this one's: between passes a vertex moves by a fraction of a mm.
    fitting_detail::Correspondences found = fitting_detail::findCorrespondences (
      face_, similarity_.apply (model_shape), target_, options_, far, level, nearest_hints_);
    correspondence_ = std::move (found.index);
    distances_ = std::move (found.distances);
    nearest_hints_ = std::move (found.nearest);
  }

  /** The farthest any vertex of \a model_shape moves from pose \a a to pose \a b (mm). */
  static double
  largestMotion (const SimilarityTransform& a, const SimilarityTransform& b, const Eigen::Matrix3Xd& model_shape)
  {
    const Eigen::Matrix3d difference = b.linear () - a.linear ();
    const Eigen::Vector3d shift = b.translation - a.translation;
    return ((difference * model_shape).colwise () + shift).colwise ().norm ().maxCoeff ();
  }

  /** The contributions moving grid vertex \a g inside \a range, and the value of the rest. */
  std::vector<CoefficientContribution>
  splitVertex (int g, const FreeRange& range, Eigen::Vector3d& fixed) const
  {
    const IndexSpan coefficients = fitter_.map_->coefficients (g);
    const double* weights = fitter_.map_->weights (g);
    std::vector<CoefficientContribution> free;
    fixed.setZero ();
    for (std::size_t k = 0; k < coefficients.size (); ++k) {
      if (range.contains (coefficients[k]))
        free.push_back ({coefficients[k], weights[k]});
      else
        fixed += weights[k] * values_.col (coefficients[k]);
    }
    return free;
  }

  std::vector<CoefficientContribution>
  split (const std::vector<CoefficientContribution>& all, const FreeRange& range, Eigen::Vector3d& fixed) const
  {
    std::vector<CoefficientContribution> free;
    fixed.setZero ();
    for (const CoefficientContribution& entry : all) {
      if (range.contains (entry.coefficient))
        free.push_back (entry);
      else
        fixed += entry.weight * values_.col (entry.coefficient);
    }
    return free;
  }

  BuiltTerm
  finish (std::unique_ptr<fitting_detail::ProjectedSynthesisCost> cost, ceres::LossFunction* loss = nullptr)
  {
    BuiltTerm built;
    built.blocks = cost->point ().parameterBlocks (weights_);
    built.cost = std::move (cost);
    built.loss = loss;
    built.patchable = true;
    return built;
  }

  /** The point of a term: a description when the term goes into a patch (level problems), else a full point. */
  SynthesisedPoint
  makePoint (const std::vector<CoefficientContribution>& free) const
  {
    return building_patches_ ? SynthesisedPoint::description (model_, free, kLayout) : SynthesisedPoint (model_, free, kLayout);
  }

  /** The surface term of grid vertex \a g, or nothing when no free coefficient moves it. */
  std::optional<BuiltTerm>
  surfaceTerm (int g, const FreeRange& range)
  {
    const int p = correspondence_[static_cast<std::size_t> (g)];
    Eigen::Vector3d fixed;
    std::vector<CoefficientContribution> free = splitVertex (g, range, fixed);
    if (free.empty ())
      return std::nullopt;
    SynthesisedPoint point = makePoint (free);
    // The fixed share moves the target: n . (sR (x_free + x_fixed) + t - p) = n . (sR x_free + t - (p - sR x_fixed)).
    const Eigen::Vector3d target = target_.points ().col (p) - similarity_.linear () * fixed;
    if (target_.hasNormal (p))
      return finish (std::make_unique<PointToPlaneResidual> (std::move (point), similarity_, target,
                                                             target_.normals ().col (p), term_scale_),
                     surface_loss_.get ());
    return finish (std::make_unique<PointToPointResidual> (std::move (point), similarity_, target, term_scale_),
                   surface_loss_.get ());
  }

  std::optional<BuiltTerm>
  temporalTerm (int g, const FreeRange& range)
  {
    Eigen::Vector3d fixed;
    std::vector<CoefficientContribution> free = splitVertex (g, range, fixed);
    if (free.empty ())
      return std::nullopt;
    return finish (std::make_unique<TemporalResidual> (makePoint (free),
                                                       Eigen::Vector3d (start_.previous_shape.col (g) - fixed),
                                                       options_.temporal_weight * term_scale_));
  }

  /** The coefficient form of the temporal term for coefficient \a c (TemporalTerm::Coefficients). */
  std::optional<BuiltTerm>
  temporalCoefficientTerm (int c)
  {
    if (!(temporal_norms_[c] > 0.0))
      return std::nullopt;
    return finish (std::make_unique<TemporalResidual> (makePoint ({{c, 1.0}}), Eigen::Vector3d (previous_values_.col (c)),
                                                       options_.temporal_weight * temporal_norms_[c]));
  }

  std::optional<BuiltTerm>
  smoothingTerm (const std::vector<CoefficientContribution>& stencil, const FreeRange& range, double weight)
  {
    Eigen::Vector3d fixed;
    std::vector<CoefficientContribution> free = split (stencil, range, fixed);
    if (free.empty ())
      return std::nullopt;
    return finish (std::make_unique<BiLaplacianSmoothingResidual> (makePoint (free), weight, fixed));
  }

  std::optional<BuiltTerm>
  landmarkTerm (const LandmarkTerm& landmark, const FreeRange& range)
  {
    Eigen::Vector3d fixed;
    std::vector<CoefficientContribution> free = split (landmark.contributions, range, fixed);
    if (free.empty ())
      return std::nullopt;
    const double rho = stage_ == FittingStage::Surface ? options_.surface_landmark_weight : options_.landmark_weight;
    const double weight = rho * unmasked_ / static_cast<double> (landmarks_.size ());
    return finish (std::make_unique<LandmarkResidual> (makePoint (free), similarity_,
                                                       landmark.target - similarity_.linear () * fixed, weight));
  }

  double
  smoothingWeight (FittingStage stage) const
  {
    return stage == FittingStage::Initialisation ? options_.landmark_smoothing_weight : options_.smoothing_weight;
  }

  bool
  temporalActive (FittingStage stage) const
  {
    return stage == FittingStage::Surface && options_.temporal_weight > 0.0 && start_.previous_shape.size () > 0;
  }

  /** Whether the temporal term of \a stage goes on the vertex terms (\a at_vertices) or on the coefficients. */
  void
  temporalForms (FittingStage stage, bool& at_vertices, bool& at_coefficients) const
  {
    const bool active = temporalActive (stage);
    at_coefficients = active && options_.temporal_term == TemporalTerm::Coefficients;
    at_vertices = active && !at_coefficients;
  }

  using SolveOutcome = fitting_detail::SolveOutcome;

  /** Adds \a terms to a problem over the coefficients of \a range, bounds them by the box prior, solves. */
  SolveOutcome
  solve (std::vector<BuiltTerm>& terms, const FreeRange& range, FittingStage stage, unsigned threads,
         ceres::EvaluationCallback* callback = nullptr)
  {
    if (terms.empty ())
      return SolveOutcome ();
    fitting_detail::BoxPrior box (true);  // before the problem: it owns the problem's manifolds
    ceres::Problem::Options problem_options;
    problem_options.evaluation_callback = callback;
    problem_options.enable_fast_removal = false;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem (problem_options);
    for (BuiltTerm& term : terms)
      problem.AddResidualBlock (term.cost.release (), term.loss, term.blocks);
    const double lambda =
      stage == FittingStage::Initialisation ? options_.landmark_box_half_width : options_.surfaceBoxHalfWidth (level_);
    std::vector<bool> fit (static_cast<std::size_t> (m2_ + m3_));
    for (int j = 0; j < m2_ + m3_; ++j)
      fit[static_cast<std::size_t> (j)] = j < m2_ ? start_.fit_identity : start_.fit_expression;
    int free_parameters = 0;
    for (int c = range.begin; c < range.end; ++c) {
      double* block = weights_.col (c).data ();
      if (problem.HasParameterBlock (block))
        free_parameters += box.bound (problem, block, m2_ + m3_, box_mean_.col (c).data (), box_stddev_.col (c).data (),
                                      reference_weights_.col (c).data (), lambda, fit);
    }
    if (free_parameters == 0)
      return SolveOutcome ();
    // The active set is the level solver's: the per-coefficient reference keeps the authors' single solve.
    const SolveOutcome outcome = options_.active_set_iterations > 0 && options_.solver == FittingSolver::LevelProblem
                                   ? fitting_detail::solveBoundedActiveSet (problem, box, options_, threads)
                                   : fitting_detail::solveBounded (problem, free_parameters, options_, threads);
    box.restore ();
    return outcome;
  }

  void
  runPass (FittingStage stage, int level, int pass)
  {
    const auto start = Clock::now ();
    level_ = level;
    stage_ = stage;
    const std::vector<int>& counts = model_.getHierarchy ().vertexCounts ();
    const FreeRange range {level == 0 ? 0 : counts[static_cast<std::size_t> (level - 1)],
                           counts[static_cast<std::size_t> (level)]};
    FitPassReport pass_report;
    pass_report.stage = stage;
    pass_report.level = level;
    pass_report.pass = pass;
    pass_report.free_coefficients = range.end - range.begin;
    pass_report.landmark_terms = static_cast<int> (landmarks_.size ());
    if (stage == FittingStage::Surface)
      for (int p : correspondence_)
        pass_report.surface_terms += p >= 0 ? 1 : 0;
    const SolveOutcome outcome = options_.solver == FittingSolver::LevelProblem ? solveLevel (stage, range)
                                                                                : solveEachCoefficient (stage, range);
    fitting_detail::recordOutcome (outcome, pass_report);
    pass_report.landmark_rms = landmarkRms ();
    pass_report.similarity_scale = similarity_.scale;
    pass_report.seconds = secondsSince (start);
    pass_report.build_seconds = std::max (0.0, pass_report.seconds - outcome.ceres_seconds);
    report_.solve_seconds += pass_report.seconds;
    report_.passes.push_back (pass_report);
  }

  /** One problem over every coefficient of the level; terms are built on all cores. */
  SolveOutcome
  solveLevel (FittingStage stage, const FreeRange& range)
  {
    const int vertices = static_cast<int> (face_.numVertices ());
    const double smoothing = smoothingWeight (stage);
    bool temporal = false, temporal_at_coefficients = false;
    temporalForms (stage, temporal, temporal_at_coefficients);
    // Vertex terms at the vertices of level + vertexSamplingLevels (level) only, weighted up by the sampling ratio.
    const int finest = model_.getHierarchy ().finestLevel ();
    const std::vector<int>& start_sampling = start_.vertex_sampling_levels_per_level;
    const int sampling = level_ < static_cast<int> (start_sampling.size ())
                           ? start_sampling[static_cast<std::size_t> (level_)]
                           : options_.vertexSamplingLevels (level_);
    const int sample_level = sampling < 0 ? finest : std::min (finest, level_ + sampling);
    const Precomputed* stencils = smoothing > 0.0 ? &fitter_.smoothingTerms (sample_level) : nullptr;
    const auto sampled = [&] (int g) { return vertex_level_[static_cast<std::size_t> (g)] <= sample_level; };
    int sampled_unmasked = 0;
    for (int g = 0; g < vertices; ++g)
      sampled_unmasked += (sampled (g) && !face_.isMasked (g)) ? 1 : 0;
    const double scale = sampled_unmasked > 0 ? static_cast<double> (unmasked_) / sampled_unmasked : 1.0;
    term_scale_ = scale;
    building_patches_ = true;
    surface_loss_ = makeSurfaceLoss (options_.surface_loss, options_.surface_loss_scale, scale);
    constexpr int kBlock = 1024;
    const int blocks = (vertices + kBlock - 1) / kBlock;
    std::vector<std::vector<BuiltTerm>> built (static_cast<std::size_t> (blocks));
    detail::parallelFor<int> (blocks, options_.threads, [&] (int block) {
      std::vector<BuiltTerm>& out = built[static_cast<std::size_t> (block)];
      const auto keep = [&] (std::optional<BuiltTerm> term) {
        if (term)
          out.push_back (std::move (*term));
      };
      for (int g = block * kBlock; g < std::min (vertices, (block + 1) * kBlock); ++g) {
        if (!sampled (g))
          continue;
        if (stage == FittingStage::Surface && correspondence_[static_cast<std::size_t> (g)] >= 0)
          keep (surfaceTerm (g, range));
        if (temporal && !face_.isMasked (g))
          keep (temporalTerm (g, range));
        if (stencils && !stencils->stencils[static_cast<std::size_t> (g)].empty ())
          keep (smoothingTerm (stencils->stencils[static_cast<std::size_t> (g)], range, smoothing * scale));
      }
    });
    std::vector<BuiltTerm> terms;
    for (std::vector<BuiltTerm>& part : built)
      for (BuiltTerm& term : part)
        terms.push_back (std::move (term));
    for (const LandmarkTerm& landmark : landmarks_)
      if (std::optional<BuiltTerm> term = landmarkTerm (landmark, range))
        terms.push_back (std::move (*term));
    if (temporal_at_coefficients)
      for (int c = range.begin; c < range.end; ++c)
        if (std::optional<BuiltTerm> term = temporalCoefficientTerm (c))
          terms.push_back (std::move (*term));
    const unsigned threads = detail::workerCount (options_.threads);
    fitting_detail::CoefficientTable table (model_, weights_, range.begin, range.end, threads);
    terms = mergeIntoPatches (model_, std::move (terms), table);
    const SolveOutcome outcome = solve (terms, range, stage, threads, &table);
    term_scale_ = 1.0;
    building_patches_ = false;
    surface_loss_ = makeSurfaceLoss (options_.surface_loss, options_.surface_loss_scale, 1.0);
    for (int c = range.begin; c < range.end; ++c)
      updateValue (c);
    return outcome;
  }

  /** The authors' scheme: every coefficient of the level on its own, in order, each seeing the others'
    * latest values (a Gauss-Seidel sweep). */
  SolveOutcome
  solveEachCoefficient (FittingStage stage, const FreeRange& range)
  {
    const double smoothing = smoothingWeight (stage);
    const Precomputed* stencils = smoothing > 0.0 ? &fitter_.smoothingIndex () : nullptr;
    bool temporal = false, temporal_at_coefficients = false;
    temporalForms (stage, temporal, temporal_at_coefficients);
    const SynthesisBasis& basis = model_.getSynthesisBasis ();
    const std::vector<int>& grid_of = gridOfHierarchy ();
    SolveOutcome total;
    std::vector<BuiltTerm> terms;
    for (int c = range.begin; c < range.end; ++c) {
      const FreeRange single {c, c + 1};
      terms.clear ();
      const auto keep = [&] (std::optional<BuiltTerm> term) {
        if (term)
          terms.push_back (std::move (*term));
      };
      for (int h : basis.supportVertices (c)) {
        const int g = grid_of[static_cast<std::size_t> (h)];
        if (stage == FittingStage::Surface && correspondence_[static_cast<std::size_t> (g)] >= 0)
          keep (surfaceTerm (g, single));
        if (temporal && !face_.isMasked (g))
          keep (temporalTerm (g, single));
      }
      if (stencils)
        for (int g : stencils->stencils_of_coefficient[static_cast<std::size_t> (c)])
          keep (smoothingTerm (stencils->stencils[static_cast<std::size_t> (g)], single, smoothing));
      for (const LandmarkTerm& landmark : landmarks_)
        keep (landmarkTerm (landmark, single));
      if (temporal_at_coefficients)
        keep (temporalCoefficientTerm (c));
      const SolveOutcome outcome = solve (terms, single, stage, 1);
      updateValue (c);
      total.initial_cost += outcome.initial_cost;
      total.final_cost += outcome.final_cost;
      total.iterations += outcome.iterations;
      total.unsuccessful_steps += outcome.unsuccessful_steps;
      total.converged = total.converged && outcome.converged;
      total.last_relative_decrease = std::max (total.last_relative_decrease, outcome.last_relative_decrease);
      total.preprocess_seconds += outcome.preprocess_seconds;
      total.evaluation_seconds += outcome.evaluation_seconds;
      total.linear_solver_seconds += outcome.linear_solver_seconds;
      total.ceres_seconds += outcome.ceres_seconds;
    }
    return total;
  }

  const std::vector<int>&
  gridOfHierarchy ()
  {
    if (grid_of_hierarchy_.empty ()) {
      const std::vector<int>& to_hierarchy = model_.gridToHierarchy ();
      grid_of_hierarchy_.resize (to_hierarchy.size ());
      for (std::size_t g = 0; g < to_hierarchy.size (); ++g)
        grid_of_hierarchy_[static_cast<std::size_t> (to_hierarchy[g])] = static_cast<int> (g);
    }
    return grid_of_hierarchy_;
  }

  const MultilinearWaveletFitter& fitter_;
  const MultilinearWaveletModel& model_;
  const FaceTemplate& face_;
  const FittingOptions& options_;
  const FittingTarget& target_;
  const FittingStart& start_;

  static constexpr SynthesisedPoint::BlockLayout kLayout = SynthesisedPoint::BlockLayout::Joint;
  /** A pose step that moves no vertex farther keeps the correspondences found before it (mm). */
  static constexpr double kCorrespondenceRefreshMm = 0.1;
  /** The pose prior's points: the unmasked grid vertices of levels 0 to this one. */
  static constexpr int kPosePriorLevel = 2;

  int m2_ = 0;
  int m3_ = 0;
  Eigen::MatrixXd weights_;            ///< (m2 + m3) x n, column c = [w2_c; w3_c]; Ceres optimises columns in place
  Eigen::MatrixXd reference_weights_;  ///< values at the start of the stage (the box widens to hold them)
  Eigen::MatrixXd box_mean_;           ///< (m2 + m3) x n: the training means, the box centres
  Eigen::MatrixXd box_stddev_;         ///< (m2 + m3) x n: the training spreads
  Eigen::Matrix3Xd values_;     ///< 3 x n, s_c (w2_c, w3_c)
  SimilarityTransform similarity_;
  double similarity_rms_ = 0.0;
  int unmasked_ = 0;
  int level_ = 0;            ///< level of the pass being solved
  FittingStage stage_ = FittingStage::Initialisation;  ///< stage of the pass being solved
  std::unique_ptr<ceres::LossFunction> surface_loss_;  ///< the surface terms' loss in the problem being built
  double term_scale_ = 1.0;  ///< weight factor of sampled vertex terms in the problem being built
  bool building_patches_ = false;  ///< terms are being built for mergeIntoPatches (the level solver)
  std::vector<LandmarkTerm> landmarks_;
  std::vector<int> correspondence_;  ///< per grid vertex: target point, or -1
  Eigen::VectorXd distances_;
  std::vector<int> grid_of_hierarchy_;
  std::vector<int> vertex_level_;  ///< per grid vertex: the level that introduces it
  std::vector<Eigen::Index> pose_prior_vertices_;  ///< the pose prior's points (none without a prior)
  Eigen::Matrix3Xd previous_values_;  ///< 3 x n: the previous shape's coefficients (TemporalTerm::Coefficients)
  std::vector<int> nearest_hints_;    ///< per grid vertex: the last search's nearest target point, or -1
  Eigen::VectorXd temporal_norms_;    ///< per coefficient: its basis function's squared norm over unmasked vertices
  FitReport report_;
};

FitResult
MultilinearWaveletFitter::fit (const FittingTarget& target, const LandmarkSet& landmarks, const FittingStart& start) const
{
  Run run (*this, target, landmarks, start);
  return run.execute ();
}

bool
FitReport::settled (double relative_change) const
{
  if (passes.empty ())
    return false;
  const FitPassReport& last = passes.back ();
  return last.converged || !(last.last_relative_decrease > relative_change);
}

bool
FitReport::converged () const
{
  return std::all_of (passes.begin (), passes.end (), [] (const FitPassReport& pass) { return pass.converged; });
}

} // namespace mlwave
} // namespace pcl
