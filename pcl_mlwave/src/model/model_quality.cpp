#include "../parallel_for.h"
#include "../stopwatch.h"
#include "model_quality_solvers.h"
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/global_multilinear_model_io.h>
#include <pcl/mlwave/io/local_wavelet_pca_io.h>
#include <pcl/mlwave/model/local_wavelet_pca.h>
#include <pcl/mlwave/model/model_quality.h>
#include <pcl/mlwave/model/multilinear_wavelet_trainer.h>
#include <pcl/mlwave/common/seeded_random.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

namespace pcl {
namespace mlwave {

namespace {

using detail::Clock;
using detail::secondsSince;

/** Shape s of the trainer layout as 3 x vertices. */
Eigen::Matrix3Xd
shapeOf (const Eigen::Ref<const Eigen::MatrixXd>& grid_shapes, Eigen::Index s)
{
  return grid_shapes.middleCols (3 * s, 3).transpose ();
}

/** Swaps the column blocks of identities \a a and \a b (3 * expressions columns each). */
void
swapIdentities (Eigen::MatrixXd& grid_shapes, int a, int b, int expressions)
{
  if (a == b)
    return;
  const Eigen::Index width = 3 * static_cast<Eigen::Index> (expressions);
  grid_shapes.middleCols (a * width, width).swap (grid_shapes.middleCols (b * width, width));
}

/** A weight drawn from the prior of one weight with training mean \a mean and spread \a spread. */
double
drawWeight (SeededRandom& random, WeightPrior prior, double mean, double spread, double box_k)
{
  return prior == WeightPrior::Gaussian ? mean + spread * random.normal () : mean + box_k * spread * random.uniform (-1.0, 1.0);
}

/** H^-1 g by Cholesky for the usual positive definite H (\a definite true); the minimum-norm least-squares
  * solution (complete orthogonal decomposition) when H is singular or nearly so (a pivot below 1e-6 of the
  * largest diagonal entry's root, i.e. a condition number beyond about 1e12). */
Eigen::VectorXd
solveSymmetric (const Eigen::MatrixXd& h, const Eigen::VectorXd& g, bool& definite)
{
  const Eigen::LLT<Eigen::MatrixXd> cholesky (h);
  definite = cholesky.info () == Eigen::Success && h.size () > 0 &&
             cholesky.matrixLLT ().diagonal ().minCoeff () > 1e-6 * std::sqrt (h.diagonal ().maxCoeff ());
  if (definite)
    return cholesky.solve (g);
  return h.completeOrthogonalDecomposition ().solve (g);
}

Eigen::VectorXd
clamped (const Eigen::VectorXd& w, const WeightBounds* bounds)
{
  return bounds ? Eigen::VectorXd (w.cwiseMax (bounds->lower).cwiseMin (bounds->upper)) : w;
}

/** Errors of reconstructed faces against the held-out originals, appended to \a errors and per identity. */
struct ErrorCollector
{
  std::vector<double> errors;
  std::vector<double> per_identity;

  void
  addIdentity (const std::vector<double>& face_errors)
  {
    double sum = 0.0;
    for (double e : face_errors)
      sum += e;
    per_identity.push_back (face_errors.empty () ? 0.0 : sum / static_cast<double> (face_errors.size ()));
    errors.insert (errors.end (), face_errors.begin (), face_errors.end ());
  }

  GeneralizationResult
  result () const
  {
    GeneralizationResult r;
    if (errors.empty ())
      return r;
    r.available = true;
    double sum = 0.0, sum2 = 0.0;
    for (double e : errors) {
      sum += e;
      sum2 += e * e;
      r.max_mm = std::max (r.max_mm, e);
    }
    const double count = static_cast<double> (errors.size ());
    r.mean_mm = sum / count;
    r.stddev_mm = std::sqrt (std::max (0.0, sum2 / count - r.mean_mm * r.mean_mm));
    r.per_identity_mm = per_identity;
    return r;
  }
};

SpecificityResult
specificityOf (const std::vector<double>& distances)
{
  SpecificityResult r;
  if (distances.empty ())
    return r;
  r.available = true;
  r.samples = static_cast<int> (distances.size ());
  double sum = 0.0, sum2 = 0.0;
  for (double d : distances) {
    sum += d;
    sum2 += d * d;
  }
  r.mean_mm = sum / r.samples;
  r.stddev_mm = std::sqrt (std::max (0.0, sum2 / r.samples - r.mean_mm * r.mean_mm));
  return r;
}

/** Wavelet coefficients (n x 3 * shapes, hierarchy order) of \a shapes (grid rows, trainer layout). */
Eigen::MatrixXd
analyseShapes (const LiftingWavelet& wavelet, const std::vector<int>& grid_to_hierarchy,
               const Eigen::Ref<const Eigen::MatrixXd>& shapes)
{
  Eigen::MatrixXd coefficients (shapes.rows (), shapes.cols ());
  for (Eigen::Index g = 0; g < shapes.rows (); ++g)
    coefficients.row (grid_to_hierarchy[static_cast<std::size_t> (g)]) = shapes.row (g);
  wavelet.analyseInPlace (coefficients);
  return coefficients;
}

/** Per-face errors of synthesised coefficients (n x 3 * faces, hierarchy order) against \a originals. */
std::vector<double>
synthesisErrors (const SynthesisBasis& basis, const std::vector<int>& grid_to_hierarchy, const Eigen::MatrixXd& coefficients,
                 const Eigen::Ref<const Eigen::MatrixXd>& originals, const std::vector<std::uint8_t>& mask)
{
  const Eigen::MatrixXd vertices = basis.synthesise (coefficients);
  std::vector<double> errors;
  for (Eigen::Index f = 0; f < coefficients.cols () / 3; ++f) {
    Eigen::Matrix3Xd face (3, originals.rows ());
    for (std::size_t g = 0; g < grid_to_hierarchy.size (); ++g)
      face.col (static_cast<Eigen::Index> (g)) = vertices.block<1, 3> (grid_to_hierarchy[g], 3 * f).transpose ();
    errors.push_back (meanVertexDistance (face, shapeOf (originals, f), mask));
  }
  return errors;
}

/** M^T M of a tall core (rows = shape dimension), accumulated over row slabs on \a threads threads. */
Eigen::MatrixXd
coreGram (const Eigen::MatrixXd& core, unsigned threads)
{
  constexpr Eigen::Index kSlab = 4096;
  const Eigen::Index slabs = (core.rows () + kSlab - 1) / kSlab;
  const unsigned workers = detail::workersFor (slabs, threads);
  std::vector<Eigen::MatrixXd> partial (workers, Eigen::MatrixXd::Zero (core.cols (), core.cols ()));
  detail::parallelForWorkers (slabs, threads, [&] (Eigen::Index b, unsigned t) {
    const Eigen::Index begin = b * kSlab, rows = std::min (kSlab, core.rows () - begin);
    partial[t].selfadjointView<Eigen::Lower> ().rankUpdate (core.middleRows (begin, rows).transpose ());
  });
  for (unsigned t = 1; t < workers; ++t)
    partial[0] += partial[t];
  return partial[0].selfadjointView<Eigen::Lower> ();
}

/** w2 (x) w3 in the core's column order j2 * m3 + j3. */
Eigen::VectorXd
kronecker (const Eigen::VectorXd& w2, const Eigen::VectorXd& w3)
{
  Eigen::VectorXd x (w2.size () * w3.size ());
  Eigen::Map<Eigen::MatrixXd> (x.data (), w3.size (), w2.size ()) = w3 * w2.transpose ();
  return x;
}

std::string
percent (double fraction)
{
  char buffer[32];
  std::snprintf (buffer, sizeof (buffer), "%.2f %%", 100.0 * fraction);
  return buffer;
}

std::string
fixed (double value, int digits)
{
  char buffer[64];
  std::snprintf (buffer, sizeof (buffer), "%.*f", digits, value);
  return buffer;
}

/** The model files' sizes: saved to \a directory when given, formatted in memory otherwise. */
template <typename Model, typename Format, typename Save> std::size_t
modelFileBytes (const Model& model, const std::string& directory, const std::string& name, Format format, Save save)
{
  if (directory.empty ())
    return format (model).size ();
  std::filesystem::create_directories (directory);
  const std::string path = (std::filesystem::path (directory) / name).string ();
  save (path, model);
  return static_cast<std::size_t> (std::filesystem::file_size (path));
}

/** Everything evaluateModelQuality shares between the models. */
struct Evaluation
{
  Eigen::MatrixXd& shapes;
  int identities;
  int expressions;
  SubdivisionHierarchy::ConstPtr hierarchy;
  FaceTemplate::ConstPtr face_template;
  const QualityOptions& options;
  unsigned threads;

  void
  log (const std::string& line) const
  {
    if (options.log)
      options.log (line);
  }

  int held () const { return std::min (options.held_out_identities, identities); }
  Eigen::Index heldOutStart () const { return 3 * static_cast<Eigen::Index> (identities - 1) * expressions; }
  Eigen::Index trainingColumns () const { return heldOutStart (); }
  Eigen::Ref<const Eigen::MatrixXd> heldOut () const { return shapes.middleCols (heldOutStart (), 3 * expressions); }

  /** Runs \a each (held-out identity) with that identity's columns moved to the end, restoring the order. */
  template <typename Each> void
  leaveOneOut (const std::string& name, const Each& each) const
  {
    for (int h = 0; h < held (); ++h) {
      const Clock::time_point start = Clock::now ();
      swapIdentities (shapes, h, identities - 1, expressions);
      try {
        each (h);
      }
      catch (...) {
        swapIdentities (shapes, h, identities - 1, expressions);
        throw;
      }
      swapIdentities (shapes, h, identities - 1, expressions);
      log (name + ": held-out identity " + std::to_string (h + 1) + " of " + std::to_string (held ()) + " in " +
           fixed (secondsSince (start), 1) + " s");
    }
  }

  /** Specificity: \a sample (index, random) -> face, for options.specificity_samples samples. */
  template <typename Sample> SpecificityResult
  specificity (std::uint64_t stream, const Sample& sample) const
  {
    const int count = options.specificity_samples;
    std::vector<double> distances (static_cast<std::size_t> (std::max (count, 0)));
    detail::parallelFor (count, threads, [&] (Eigen::Index s) {
      SeededRandom random = SeededRandom::stream (options.seed + stream, static_cast<std::uint64_t> (s));
      const Eigen::Matrix3Xd face = sample (static_cast<int> (s), random);
      distances[static_cast<std::size_t> (s)] = nearestShapeDistance (face, shapes, face_template->mask ());
    });
    return specificityOf (distances);
  }

  ModelQuality multilinearWavelet () const;
  ModelQuality globalMultilinear () const;
  ModelQuality localWaveletPca () const;
};

ModelQuality
Evaluation::multilinearWavelet () const
{
  ModelQuality quality;
  quality.model = QualityModel::MultilinearWavelet;
  const int m2 = options.mlw_identity_rank, m3 = options.mlw_expression_rank;
  const int n = hierarchy->numCoefficients ();
  quality.truncation = "m2 = " + std::to_string (m2) + ", m3 = " + std::to_string (m3) + " per coefficient";
  quality.weights_per_face = static_cast<Eigen::Index> (m2 + m3) * n;
  MultilinearWaveletTrainer::Options train_options;
  train_options.identity_rank = m2;
  train_options.expression_rank = m3;
  train_options.basis = options.basis;
  train_options.threads = threads;
  const MultilinearWaveletTrainer trainer (hierarchy, face_template);
  {
    // The model files' format belongs to the model module's own I/O; no size is measured here.
    const Clock::time_point start = Clock::now ();
    const MultilinearWaveletModel model = trainer.train (shapes, identities, expressions, train_options);
    quality.training_seconds = secondsSince (start);
    log ("multilinear wavelet: trained in " + fixed (quality.training_seconds, 1) + " s");
    MultilinearWaveletTrainingDetails details;
    details.want_spectra = true;
    trainer.train (shapes, identities, expressions, train_options, &details);
    quality.compactness.push_back ({"identity", cumulativeVarianceFraction (details.identity_variances.rowwise ().sum ()), m2});
    quality.compactness.push_back (
      {"expression", cumulativeVarianceFraction (details.expression_variances.rowwise ().sum ()), m3});
    const auto& k = model.getCoefficients ();
    quality.specificity = specificity (1, [&] (int, SeededRandom& random) {
      Eigen::MatrixXd w2 (m2, n), w3 (m3, n);
      for (int c = 0; c < n; ++c) {
        for (int j = 0; j < m2; ++j)
          w2 (j, c) = drawWeight (random, options.prior, k.identity_mean (j, c), k.identity_stddev (j, c), options.box_k);
        for (int j = 0; j < m3; ++j)
          w3 (j, c) = drawWeight (random, options.prior, k.expression_mean (j, c), k.expression_stddev (j, c), options.box_k);
      }
      return model.synthesise (w2, w3);
    });
  }

  ErrorCollector shape_errors, identity_errors, box_errors;
  leaveOneOut ("multilinear wavelet", [&] (int) {
    MultilinearWaveletTrainingDetails details;
    const MultilinearWaveletModel model =
      trainer.train (shapes.leftCols (trainingColumns ()), identities - 1, expressions, train_options, &details);
    const auto& k = model.getCoefficients ();
    const Eigen::MatrixXd held_coefficients = analyseShapes (model.getWavelet (), model.gridToHierarchy (), heldOut ());
    Eigen::MatrixXd shape_fit (n, 3 * expressions), identity_fit (n, 3 * expressions), box_fit (n, 3 * expressions);
    detail::parallelFor (n, threads, [&] (Eigen::Index ci) {
      const int c = static_cast<int> (ci);
      const Eigen::Map<const Eigen::Matrix3Xd> core (k.core.col (c).data (), 3, m2 * m3);
      const Eigen::MatrixXd gram = core.transpose () * core;
      const Eigen::Map<const Eigen::MatrixXd> u3 (details.expression_weights.col (c).data (), expressions, m3);
      const WeightBounds bounds2 = boxBounds (k.identity_mean.col (c), k.identity_stddev.col (c), options.box_k);
      const WeightBounds bounds3 = boxBounds (k.expression_mean.col (c), k.expression_stddev.col (c), options.box_k);
      AlsOptions free_als, box_als;
      free_als.iterations = box_als.iterations = options.als_iterations;
      box_als.identity_bounds = &bounds2;
      box_als.expression_bounds = &bounds3;
      Eigen::MatrixXd h2_sum = Eigen::MatrixXd::Zero (m2, m2), h2;
      Eigen::VectorXd g2_sum = Eigen::VectorXd::Zero (m2), g2;
      Eigen::Vector3d value;
      for (int e = 0; e < expressions; ++e) {
        const Eigen::Vector3d target = held_coefficients.block<1, 3> (c, 3 * e).transpose ();
        const Eigen::VectorXd rhs = core.transpose () * (target - k.mean.col (c));
        const Eigen::VectorXd known = u3.row (e).transpose ();
        Eigen::VectorXd w2 = k.identity_mean.col (c), w3 = known;
        alternatingLeastSquares (gram, rhs, w2, w3, free_als);
        model.evaluateCoefficient (c, w2, w3, value);
        shape_fit.block<1, 3> (c, 3 * e) = value.transpose ();
        w2 = clamped (k.identity_mean.col (c), &bounds2);
        w3 = clamped (known, &bounds3);
        alternatingLeastSquares (gram, rhs, w2, w3, box_als);
        model.evaluateCoefficient (c, w2, w3, value);
        box_fit.block<1, 3> (c, 3 * e) = value.transpose ();
        identitySystem (gram, rhs, known, h2, g2);
        h2_sum += h2;
        g2_sum += g2;
      }
      const Eigen::VectorXd w2 = solveQuadratic (h2_sum, g2_sum);
      for (int e = 0; e < expressions; ++e) {
        model.evaluateCoefficient (c, w2, u3.row (e).transpose (), value);
        identity_fit.block<1, 3> (c, 3 * e) = value.transpose ();
      }
    });
    const auto& mask = face_template->mask ();
    shape_errors.addIdentity (synthesisErrors (model.getSynthesisBasis (), model.gridToHierarchy (), shape_fit, heldOut (), mask));
    identity_errors.addIdentity (
      synthesisErrors (model.getSynthesisBasis (), model.gridToHierarchy (), identity_fit, heldOut (), mask));
    box_errors.addIdentity (synthesisErrors (model.getSynthesisBasis (), model.gridToHierarchy (), box_fit, heldOut (), mask));
  });
  quality.shape = shape_errors.result ();
  quality.identity = identity_errors.result ();
  quality.box = box_errors.result ();
  return quality;
}

ModelQuality
Evaluation::globalMultilinear () const
{
  ModelQuality quality;
  quality.model = QualityModel::GlobalMultilinear;
  GlobalMultilinearOptions global = options.global;
  global.threads = threads;
  int m2 = 0, m3 = 0;
  {
    const Clock::time_point start = Clock::now ();
    const GlobalMultilinearModel model = GlobalMultilinearModel::train (face_template, shapes, identities, expressions, global);
    quality.training_seconds = secondsSince (start);
    m2 = model.identityRank ();
    m3 = model.expressionRank ();
    log ("global multilinear: trained in " + fixed (quality.training_seconds, 1) + " s, ranks " + std::to_string (m2) +
         " x " + std::to_string (m3));
    quality.truncation = "m2 = " + std::to_string (m2) + " (" + percent (model.keptIdentityVariance ()) + "), m3 = " +
                         std::to_string (m3) + " (" + percent (model.keptExpressionVariance ()) + ")";
    quality.weights_per_face = m2 + m3;
    quality.compactness.push_back (
      {"identity", cumulativeVarianceFraction (model.getSpectra ().identity.array ().square ().matrix ()), m2});
    quality.compactness.push_back (
      {"expression", cumulativeVarianceFraction (model.getSpectra ().expression.array ().square ().matrix ()), m3});
    quality.file_bytes = modelFileBytes (model, options.model_directory, "global_multilinear.mlwg",
                                         formatGlobalMultilinearModel, saveGlobalMultilinearModel);
    const auto& id = model.getIdentityStatistics ();
    const auto& ex = model.getExpressionStatistics ();
    quality.specificity = specificity (2, [&] (int, SeededRandom& random) {
      Eigen::VectorXd w2 (m2), w3 (m3);
      for (int j = 0; j < m2; ++j)
        w2[j] = drawWeight (random, options.prior, id.mean[j], id.stddev[j], options.box_k);
      for (int j = 0; j < m3; ++j)
        w3[j] = drawWeight (random, options.prior, ex.mean[j], ex.stddev[j], options.box_k);
      return model.evaluate (w2, w3);
    });
  }

  // Leave-one-out models keep the ranks chosen on the whole database.
  global.identity_rank = std::min (m2, identities - 1);
  global.expression_rank = m3;
  ErrorCollector shape_errors, identity_errors, box_errors;
  leaveOneOut ("global multilinear", [&] (int) {
    const GlobalMultilinearModel model =
      GlobalMultilinearModel::train (face_template, shapes.leftCols (trainingColumns ()), identities - 1, expressions, global);
    const MultilinearModel& tensor = model.getTensor ();
    const Eigen::MatrixXd& core = tensor.getCore ();
    const int r2 = model.identityRank (), r3 = model.expressionRank ();
    const Eigen::MatrixXd gram = coreGram (core, threads);
    const Eigen::Index d1 = core.rows ();
    Eigen::MatrixXd targets (d1, expressions);
    for (int e = 0; e < expressions; ++e)
      targets.col (e) = Eigen::Map<const Eigen::VectorXd> (shapeOf (heldOut (), e).data (), d1) - tensor.getMean ();
    const Eigen::MatrixXd rhs = core.transpose () * targets;
    const WeightBounds bounds2 = boxBounds (model.getIdentityStatistics ().mean, model.getIdentityStatistics ().stddev,
                                            options.box_k);
    const WeightBounds bounds3 = boxBounds (model.getExpressionStatistics ().mean,
                                            model.getExpressionStatistics ().stddev, options.box_k);
    // Products w2 (x) w3 of the three fits, one column per face: shape, box, identity.
    Eigen::MatrixXd products (static_cast<Eigen::Index> (r2) * r3, 3 * expressions);
    std::vector<Eigen::MatrixXd> h2s (static_cast<std::size_t> (expressions));
    std::vector<Eigen::VectorXd> g2s (static_cast<std::size_t> (expressions));
    detail::parallelFor (expressions, threads, [&] (Eigen::Index e) {
      AlsOptions free_als, box_als;
      free_als.iterations = box_als.iterations = options.als_iterations;
      box_als.identity_bounds = &bounds2;
      box_als.expression_bounds = &bounds3;
      const Eigen::VectorXd known = model.trainingExpressionWeights (static_cast<int> (e));
      const Eigen::VectorXd r = rhs.col (e);
      Eigen::VectorXd w2 = model.getIdentityStatistics ().mean, w3 = known;
      alternatingLeastSquares (gram, r, w2, w3, free_als);
      products.col (e) = kronecker (w2, w3);
      w2 = clamped (model.getIdentityStatistics ().mean, &bounds2);
      w3 = clamped (known, &bounds3);
      alternatingLeastSquares (gram, r, w2, w3, box_als);
      products.col (expressions + e) = kronecker (w2, w3);
      identitySystem (gram, r, known, h2s[static_cast<std::size_t> (e)], g2s[static_cast<std::size_t> (e)]);
    });
    Eigen::MatrixXd h2_sum = Eigen::MatrixXd::Zero (r2, r2);
    Eigen::VectorXd g2_sum = Eigen::VectorXd::Zero (r2);
    for (int e = 0; e < expressions; ++e) {
      h2_sum += h2s[static_cast<std::size_t> (e)];
      g2_sum += g2s[static_cast<std::size_t> (e)];
    }
    const Eigen::VectorXd shared = solveQuadratic (h2_sum, g2_sum);
    for (int e = 0; e < expressions; ++e)
      products.col (2 * expressions + e) = kronecker (shared, model.trainingExpressionWeights (e));
    const Eigen::MatrixXd faces = (core * products).colwise () + tensor.getMean ();
    const auto& mask = face_template->mask ();
    std::vector<double> shape, box, identity;
    for (int e = 0; e < expressions; ++e) {
      const Eigen::Matrix3Xd original = shapeOf (heldOut (), e);
      const auto face = [&] (int column) {
        return Eigen::Matrix3Xd (Eigen::Map<const Eigen::Matrix3Xd> (faces.col (column).data (), 3, d1 / 3));
      };
      shape.push_back (meanVertexDistance (face (e), original, mask));
      box.push_back (meanVertexDistance (face (expressions + e), original, mask));
      identity.push_back (meanVertexDistance (face (2 * expressions + e), original, mask));
    }
    shape_errors.addIdentity (shape);
    box_errors.addIdentity (box);
    identity_errors.addIdentity (identity);
  });
  quality.shape = shape_errors.result ();
  quality.identity = identity_errors.result ();
  quality.box = box_errors.result ();
  return quality;
}

ModelQuality
Evaluation::localWaveletPca () const
{
  ModelQuality quality;
  quality.model = QualityModel::LocalWaveletPca;
  const int n = hierarchy->numCoefficients ();
  quality.truncation = "3 components per coefficient and expression";
  quality.weights_per_face = 3 * static_cast<Eigen::Index> (n);
  LocalWaveletPcaTrainer::Options train_options;
  train_options.basis = options.basis;
  train_options.threads = threads;
  const LocalWaveletPcaTrainer trainer (hierarchy, face_template);
  {
    const Clock::time_point start = Clock::now ();
    const LocalWaveletPca model = trainer.train (shapes, identities, expressions, train_options);
    quality.training_seconds = secondsSince (start);
    log ("local wavelet PCA: trained in " + fixed (quality.training_seconds, 1) + " s");
    Eigen::Vector3d variances = Eigen::Vector3d::Zero ();
    for (int e = 0; e < expressions; ++e)
      variances += model.expression (e).stddev.array ().square ().matrix ().rowwise ().sum ();
    quality.compactness.push_back ({"pca", cumulativeVarianceFraction (variances), 3});
    quality.file_bytes =
      modelFileBytes (model, options.model_directory, "local_wavelet_pca.mlwl", formatLocalWaveletPca, saveLocalWaveletPca);
    quality.specificity = specificity (3, [&] (int s, SeededRandom& random) {
      const int e = s % expressions;
      const Eigen::Matrix3Xd& spread = model.expression (e).stddev;
      Eigen::Matrix3Xd w (3, n);
      for (int c = 0; c < n; ++c)
        for (int j = 0; j < 3; ++j)
          w (j, c) = drawWeight (random, options.prior, 0.0, spread (j, c), options.box_k);
      return model.synthesise (e, w);
    });
  }

  ErrorCollector shape_errors, box_errors;
  leaveOneOut ("local wavelet PCA", [&] (int) {
    const LocalWaveletPca model =
      trainer.train (shapes.leftCols (trainingColumns ()), identities - 1, expressions, train_options);
    const Eigen::MatrixXd held_coefficients = analyseShapes (model.getWavelet (), model.gridToHierarchy (), heldOut ());
    Eigen::MatrixXd shape_fit (n, 3 * expressions), box_fit (n, 3 * expressions);
    for (int e = 0; e < expressions; ++e) {
      const Eigen::Matrix3Xd weights = model.project (e, held_coefficients.middleCols (3 * e, 3));
      const Eigen::Matrix3Xd bound = options.box_k * model.expression (e).stddev;
      shape_fit.middleCols (3 * e, 3) = model.coefficientsFor (e, weights);
      box_fit.middleCols (3 * e, 3) = model.coefficientsFor (e, weights.cwiseMax (-bound).cwiseMin (bound));
    }
    const auto& mask = face_template->mask ();
    shape_errors.addIdentity (synthesisErrors (model.getSynthesisBasis (), model.gridToHierarchy (), shape_fit, heldOut (), mask));
    box_errors.addIdentity (synthesisErrors (model.getSynthesisBasis (), model.gridToHierarchy (), box_fit, heldOut (), mask));
  });
  quality.shape = shape_errors.result ();
  quality.box = box_errors.result ();
  return quality;
}

} // namespace

std::string
toString (QualityModel model)
{
  switch (model) {
  case QualityModel::MultilinearWavelet: return "multilinear wavelet";
  case QualityModel::GlobalMultilinear: return "global multilinear";
  case QualityModel::LocalWaveletPca: return "local wavelet PCA";
  }
  return "unknown";
}

std::string
toString (WeightPrior prior)
{
  return prior == WeightPrior::Gaussian ? "gaussian" : "box";
}

WeightPrior
parseWeightPrior (const std::string& text)
{
  if (text == "gaussian")
    return WeightPrior::Gaussian;
  if (text == "box")
    return WeightPrior::Box;
  throw InvalidInputError ("unknown weight prior '" + text + "' (gaussian or box)");
}

double
meanVertexDistance (const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b, const std::vector<std::uint8_t>& mask)
{
  if (a.cols () != b.cols () || (!mask.empty () && mask.size () != static_cast<std::size_t> (a.cols ())))
    throw InvalidInputError ("distance between shapes of " + std::to_string (a.cols ()) + " and " +
                             std::to_string (b.cols ()) + " vertices with a mask of " + std::to_string (mask.size ()));
  double sum = 0.0;
  Eigen::Index count = 0;
  for (Eigen::Index g = 0; g < a.cols (); ++g)
    if (mask.empty () || mask[static_cast<std::size_t> (g)] == 0) {
      sum += (a.col (g) - b.col (g)).norm ();
      ++count;
    }
  return count > 0 ? sum / static_cast<double> (count) : 0.0;
}

double
nearestShapeDistance (const Eigen::Matrix3Xd& face, const Eigen::Ref<const Eigen::MatrixXd>& grid_shapes,
                      const std::vector<std::uint8_t>& mask)
{
  const Eigen::Index n = face.cols ();
  if (grid_shapes.rows () != n || grid_shapes.cols () % 3 != 0 || grid_shapes.cols () == 0 ||
      (!mask.empty () && mask.size () != static_cast<std::size_t> (n)))
    throw InvalidInputError ("nearest shape of a face of " + std::to_string (n) + " vertices among " +
                             std::to_string (grid_shapes.rows ()) + " x " + std::to_string (grid_shapes.cols ()) +
                             " training data");
  std::vector<Eigen::Index> vertices;
  for (Eigen::Index g = 0; g < n; ++g)
    if (mask.empty () || mask[static_cast<std::size_t> (g)] == 0)
      vertices.push_back (g);
  if (vertices.empty ())
    return 0.0;
  const double count = static_cast<double> (vertices.size ());
  double best = std::numeric_limits<double>::infinity ();
  for (Eigen::Index s = 0; s < grid_shapes.cols () / 3; ++s) {
    const auto x = grid_shapes.col (3 * s), y = grid_shapes.col (3 * s + 1), z = grid_shapes.col (3 * s + 2);
    // Stop summing a shape as soon as it cannot beat the best one.
    const double limit = best * count;
    double sum = 0.0;
    std::size_t k = 0;
    for (; k < vertices.size () && sum <= limit; ++k) {
      const Eigen::Index g = vertices[k];
      sum += std::sqrt ((face (0, g) - x[g]) * (face (0, g) - x[g]) + (face (1, g) - y[g]) * (face (1, g) - y[g]) +
                        (face (2, g) - z[g]) * (face (2, g) - z[g]));
    }
    if (k == vertices.size () && sum / count < best)
      best = sum / count;
  }
  return best;
}

Eigen::VectorXd
cumulativeVarianceFraction (const Eigen::VectorXd& variances)
{
  Eigen::VectorXd cumulative (variances.size ());
  const double total = variances.sum ();
  double running = 0.0;
  for (Eigen::Index k = 0; k < variances.size (); ++k) {
    running += variances[k];
    cumulative[k] = total > 0.0 ? std::min (1.0, running / total) : 1.0;
  }
  return cumulative;
}

WeightBounds
boxBounds (const Eigen::VectorXd& mean, const Eigen::VectorXd& spread, double k)
{
  if (mean.size () != spread.size () || !(k >= 0.0))
    throw InvalidInputError ("box bounds need a mean and a spread of the same size and k >= 0");
  return {mean - k * spread.cwiseAbs (), mean + k * spread.cwiseAbs ()};
}

Eigen::VectorXd
solveQuadratic (const Eigen::MatrixXd& h, const Eigen::VectorXd& g, const WeightBounds* bounds)
{
  const Eigen::Index m = g.size ();
  if (h.rows () != m || h.cols () != m || (bounds && (bounds->lower.size () != m || bounds->upper.size () != m)))
    throw InvalidInputError ("quadratic of " + std::to_string (h.rows ()) + " x " + std::to_string (h.cols ()) +
                             " with a right-hand side of " + std::to_string (m));
  bool definite = false;
  const Eigen::VectorXd free = solveSymmetric (h, g, definite);
  if (!bounds)
    return free;
  Eigen::VectorXd w = clamped (free, bounds);
  // The clamped solution is the answer when nothing was clamped, unless H w = g has no solution (the
  // quadratic is then unbounded below along a null direction, which the box stops).
  const bool consistent = definite || (h * free - g).norm () <= 1e-10 * std::max (g.norm (), 1e-300);
  if (w == free && consistent)
    return w;
  // Primal active set: minimise over the free coordinates with the others held at their bounds; step back to
  // the box when that leaves it (fixing the blocking coordinate), release the bound coordinate whose gradient
  // points most into the box when the subproblem's minimum is feasible. Finite for a convex quadratic.
  std::vector<bool> fixed (static_cast<std::size_t> (m));
  for (Eigen::Index i = 0; i < m; ++i)
    fixed[static_cast<std::size_t> (i)] = w[i] != free[i];
  const double scale = g.cwiseAbs ().maxCoeff () + h.cwiseAbs ().maxCoeff () * (1.0 + free.cwiseAbs ().maxCoeff ());
  const double tolerance = 1e-12 * std::max (scale, 1e-300);
  std::vector<Eigen::Index> free_set;
  for (int iteration = 0; iteration < 10 * static_cast<int> (m) + 10; ++iteration) {
    free_set.clear ();
    for (Eigen::Index i = 0; i < m; ++i)
      if (!fixed[static_cast<std::size_t> (i)])
        free_set.push_back (i);
    const Eigen::Index f = static_cast<Eigen::Index> (free_set.size ());
    Eigen::VectorXd target (f);
    if (f > 0) {
      Eigen::MatrixXd h_ff (f, f);
      Eigen::VectorXd rhs (f);
      for (Eigen::Index a = 0; a < f; ++a) {
        rhs[a] = g[free_set[a]];
        for (Eigen::Index j = 0; j < m; ++j)
          if (fixed[static_cast<std::size_t> (j)])
            rhs[a] -= h (free_set[a], j) * w[j];
        for (Eigen::Index b = 0; b < f; ++b)
          h_ff (a, b) = h (free_set[a], free_set[b]);
      }
      bool sub_definite = false;
      target = solveSymmetric (h_ff, rhs, sub_definite);
      // A singular subproblem whose right-hand side leaves the range of H is unbounded below along the
      // residual (a null direction, objective falling linearly): go along it until a bound blocks.
      const Eigen::VectorXd residual = sub_definite ? Eigen::VectorXd::Zero (f) : Eigen::VectorXd (rhs - h_ff * target);
      if (!sub_definite && residual.norm () > 1e-10 * std::max (rhs.norm (), 1e-300)) {
        Eigen::VectorXd current (f);
        for (Eigen::Index a = 0; a < f; ++a)
          current[a] = w[free_set[a]];
        double reach = std::numeric_limits<double>::infinity ();
        for (Eigen::Index a = 0; a < f; ++a) {
          const Eigen::Index i = free_set[a];
          if (residual[a] > 0.0)
            reach = std::min (reach, (bounds->upper[i] - w[i]) / residual[a]);
          else if (residual[a] < 0.0)
            reach = std::min (reach, (bounds->lower[i] - w[i]) / residual[a]);
        }
        if (!std::isfinite (reach))
          return w;  // unbounded below and no bound in the way: cannot happen in a box
        target = current + 2.0 * reach * residual;  // beyond the box, so the step below stops at the bound
      }
    }
    // The largest step towards the subproblem's minimum that stays in the box.
    double step = 1.0;
    Eigen::Index blocking = -1;
    double blocking_bound = 0.0;
    for (Eigen::Index a = 0; a < f; ++a) {
      const Eigen::Index i = free_set[a];
      const double delta = target[a] - w[i];
      const double bound = delta > 0.0 ? bounds->upper[i] : bounds->lower[i];
      if (delta != 0.0 && std::abs (bound - w[i]) < step * std::abs (delta)) {
        step = std::abs (bound - w[i]) / std::abs (delta);
        blocking = i;
        blocking_bound = bound;
      }
    }
    for (Eigen::Index a = 0; a < f; ++a) {
      const Eigen::Index i = free_set[a];
      w[i] = std::clamp (w[i] + step * (target[a] - w[i]), bounds->lower[i], bounds->upper[i]);
    }
    if (blocking >= 0) {
      w[blocking] = blocking_bound;
      fixed[static_cast<std::size_t> (blocking)] = true;
      continue;
    }
    // Optimal on the free set: release the most violating bound coordinate, or stop.
    const Eigen::VectorXd gradient = h * w - g;
    Eigen::Index release = -1;
    double worst = tolerance;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (!fixed[static_cast<std::size_t> (i)])
        continue;
      const bool at_lower = w[i] <= bounds->lower[i];
      const double into_box = at_lower ? -gradient[i] : gradient[i];  // > 0: moving inwards lowers the objective
      if (bounds->lower[i] < bounds->upper[i] && into_box > worst) {
        worst = into_box;
        release = i;
      }
    }
    if (release < 0)
      return w;
    fixed[static_cast<std::size_t> (release)] = false;
  }
  return w;  // iteration cap reached (degenerate cycling): w is feasible and no worse than the clamped start
}

void
identitySystem (const Eigen::MatrixXd& gram, const Eigen::VectorXd& rhs, const Eigen::VectorXd& w3, Eigen::MatrixXd& h2,
                Eigen::VectorXd& g2)
{
  const Eigen::Index m3 = w3.size (), p = rhs.size ();
  if (m3 < 1 || p % m3 != 0 || gram.rows () != p || gram.cols () != p)
    throw InvalidInputError ("bilinear system of " + std::to_string (p) + " products with " + std::to_string (m3) +
                             " expression weights");
  const Eigen::Index m2 = p / m3;
  h2.resize (m2, m2);
  Eigen::VectorXd column (p);
  for (Eigen::Index c = 0; c < m2; ++c) {
    column.noalias () = gram.middleCols (c * m3, m3) * w3;  // G K, column c
    h2.col (c).noalias () = Eigen::Map<const Eigen::MatrixXd> (column.data (), m3, m2).transpose () * w3;
  }
  g2.noalias () = Eigen::Map<const Eigen::MatrixXd> (rhs.data (), m3, m2).transpose () * w3;
}

void
expressionSystem (const Eigen::MatrixXd& gram, const Eigen::VectorXd& rhs, const Eigen::VectorXd& w2, Eigen::MatrixXd& h3,
                  Eigen::VectorXd& g3)
{
  const Eigen::Index m2 = w2.size (), p = rhs.size ();
  if (m2 < 1 || p % m2 != 0 || gram.rows () != p || gram.cols () != p)
    throw InvalidInputError ("bilinear system of " + std::to_string (p) + " products with " + std::to_string (m2) +
                             " identity weights");
  const Eigen::Index m3 = p / m2;
  h3.resize (m3, m3);
  Eigen::VectorXd column (p);
  for (Eigen::Index d = 0; d < m3; ++d) {
    // Columns c m3 + d of G for c = 0 .. m2 - 1, weighted by w2.
    const Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> columns (gram.data () + d * p, p, m2,
                                                                               Eigen::OuterStride<> (m3 * p));
    column.noalias () = columns * w2;
    h3.col (d).noalias () = Eigen::Map<const Eigen::MatrixXd> (column.data (), m3, m2) * w2;
  }
  g3.noalias () = Eigen::Map<const Eigen::MatrixXd> (rhs.data (), m3, m2) * w2;
}

double
alternatingLeastSquares (const Eigen::MatrixXd& gram, const Eigen::VectorXd& rhs, Eigen::VectorXd& w2,
                         Eigen::VectorXd& w3, const AlsOptions& options)
{
  if (w2.size () * w3.size () != rhs.size ())
    throw InvalidInputError ("weights of sizes " + std::to_string (w2.size ()) + " and " + std::to_string (w3.size ()) +
                             " for " + std::to_string (rhs.size ()) + " products");
  Eigen::MatrixXd h;
  Eigen::VectorXd g;
  const auto objective = [&] (const Eigen::VectorXd& w) { return w.dot (h * w) - 2.0 * g.dot (w); };
  w2 = clamped (w2, options.identity_bounds);
  w3 = clamped (w3, options.expression_bounds);
  double previous = std::numeric_limits<double>::infinity (), current = 0.0;
  for (int iteration = 0; iteration < std::max (options.iterations, 1); ++iteration) {
    identitySystem (gram, rhs, w3, h, g);
    w2 = solveQuadratic (h, g, options.identity_bounds);
    expressionSystem (gram, rhs, w2, h, g);
    w3 = solveQuadratic (h, g, options.expression_bounds);
    current = objective (w3);
    if (previous - current <= options.tolerance * std::abs (current))
      break;
    previous = current;
  }
  return current;
}

QualityReport
evaluateModelQuality (Eigen::MatrixXd& grid_shapes, int identities, int expressions,
                      const SubdivisionHierarchy::ConstPtr& hierarchy, const FaceTemplate::ConstPtr& face_template,
                      const QualityOptions& options)
{
  if (!hierarchy || !face_template)
    throw InvalidInputError ("model quality needs a hierarchy and a face template");
  if (identities < 3 || expressions < 1 || grid_shapes.rows () != face_template->numVertices () ||
      grid_shapes.cols () != 3 * static_cast<Eigen::Index> (identities) * expressions)
    throw InvalidInputError ("model quality needs at least 3 identities and data of " +
                             std::to_string (face_template->numVertices ()) + " x 3 * identities * expressions, got " +
                             std::to_string (grid_shapes.rows ()) + " x " + std::to_string (grid_shapes.cols ()));
  if (options.held_out_identities < 0 || options.specificity_samples < 0 || !(options.box_k >= 0.0) ||
      options.als_iterations < 1)
    throw InvalidInputError ("model quality options: held-out identities and samples must be >= 0, box k >= 0, "
                             "ALS iterations >= 1");
  const Clock::time_point start = Clock::now ();
  const unsigned threads = detail::workerCount (options.threads);
  const Evaluation evaluation {grid_shapes, identities, expressions, hierarchy, face_template, options, threads};
  QualityReport report;
  report.identities = identities;
  report.expressions = expressions;
  report.vertices = face_template->numVertices ();
  report.unmasked_vertices = face_template->numUnmasked ();
  report.held_out_identities = evaluation.held ();
  report.specificity_samples = options.specificity_samples;
  report.prior = options.prior;
  report.box_k = options.box_k;
  for (QualityModel model : options.models)
    switch (model) {
    case QualityModel::MultilinearWavelet: report.models.push_back (evaluation.multilinearWavelet ()); break;
    case QualityModel::GlobalMultilinear: report.models.push_back (evaluation.globalMultilinear ()); break;
    case QualityModel::LocalWaveletPca: report.models.push_back (evaluation.localWaveletPca ()); break;
    }
  report.seconds = secondsSince (start);
  return report;
}

std::string
formatQualityMarkdown (const QualityReport& report)
{
  std::ostringstream out;
  out << "# Model quality\n\n"
      << "Database: " << report.identities << " identities x " << report.expressions << " expressions on "
      << report.vertices << " grid vertices (" << report.unmasked_vertices << " unmasked). "
      << "Distances are mean per-vertex Euclidean distances (mm) over the unmasked vertices.\n\n"
      << "- Compactness: share of each mode's variance kept by the model's truncation (the multilinear wavelet "
         "model's per-coefficient spectra are summed over coefficients, in wavelet-coefficient space).\n"
      << "- Generalization: leave one identity out (" << report.held_out_identities
      << " held-out identities, all expressions each). *shape*: each face alone, all weights free; *identity*: one "
         "identity code per subject for all its faces, expression weights fixed to the known expressions' "
         "training weights; *box*: as shape, every weight within mean +- "
      << fixed (report.box_k, 2) << " training spreads.\n"
      << "- Specificity: " << report.specificity_samples << " random faces per model (" << toString (report.prior)
      << " prior" << (report.prior == WeightPrior::Box ? ", k = " + fixed (report.box_k, 2) : std::string ())
      << "), distance to the nearest training face.\n\n"
      << "| model | truncation | weights per face | training (s) | file (MB) | kept variance | generalization shape (mm) "
         "| generalization identity (mm) | generalization box (mm) | specificity (mm) |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
  const auto generalization = [] (const GeneralizationResult& g) {
    return g.available ? fixed (g.mean_mm, 3) + " +- " + fixed (g.stddev_mm, 3) : std::string ("n/a");
  };
  for (const ModelQuality& m : report.models) {
    std::string kept;
    for (const CompactnessCurve& curve : m.compactness) {
      if (!kept.empty ())
        kept += ", ";
      const Eigen::Index at = std::min<Eigen::Index> (curve.rank, curve.cumulative.size ()) - 1;
      kept += curve.mode + " " + (at >= 0 ? percent (curve.cumulative[at]) : std::string ("n/a"));
    }
    out << "| " << toString (m.model) << " | " << m.truncation << " | " << m.weights_per_face << " | "
        << fixed (m.training_seconds, 1) << " | "
        << (m.file_bytes > 0 ? fixed (static_cast<double> (m.file_bytes) / 1e6, 2) : std::string ("n/a")) << " | " << kept
        << " | " << generalization (m.shape) << " | " << generalization (m.identity) << " | " << generalization (m.box)
        << " | "
        << (m.specificity.available ? fixed (m.specificity.mean_mm, 3) + " +- " + fixed (m.specificity.stddev_mm, 3)
                                    : std::string ("n/a"))
        << " |\n";
  }
  out << "\nTotal evaluation time: " << fixed (report.seconds, 1) << " s.\n";
  return out.str ();
}

std::string
formatQualityCsv (const QualityReport& report)
{
  std::ostringstream out;
  out << "model,truncation,weights_per_face,training_s,file_bytes,generalization_shape_mm,generalization_shape_sd_mm,"
         "generalization_identity_mm,generalization_identity_sd_mm,generalization_box_mm,generalization_box_sd_mm,"
         "specificity_mm,specificity_sd_mm,identities,expressions,held_out,samples,prior,box_k\n";
  const auto value = [] (bool available, double v) { return available ? fixed (v, 6) : std::string (); };
  for (const ModelQuality& m : report.models)
    out << toString (m.model) << ",\"" << m.truncation << "\"," << m.weights_per_face << "," << fixed (m.training_seconds, 3)
        << "," << m.file_bytes << "," << value (m.shape.available, m.shape.mean_mm) << ","
        << value (m.shape.available, m.shape.stddev_mm) << "," << value (m.identity.available, m.identity.mean_mm) << ","
        << value (m.identity.available, m.identity.stddev_mm) << "," << value (m.box.available, m.box.mean_mm) << ","
        << value (m.box.available, m.box.stddev_mm) << "," << value (m.specificity.available, m.specificity.mean_mm)
        << "," << value (m.specificity.available, m.specificity.stddev_mm) << "," << report.identities << ","
        << report.expressions << "," << report.held_out_identities << "," << report.specificity_samples << ","
        << toString (report.prior) << "," << fixed (report.box_k, 3) << "\n";
  return out.str ();
}

std::string
formatCompactnessCsv (const QualityReport& report)
{
  std::ostringstream out;
  out << "model,mode,components,cumulative_variance\n";
  for (const ModelQuality& m : report.models)
    for (const CompactnessCurve& curve : m.compactness)
      for (Eigen::Index k = 0; k < curve.cumulative.size (); ++k)
        out << toString (m.model) << "," << curve.mode << "," << k + 1 << "," << fixed (curve.cumulative[k], 9) << "\n";
  return out.str ();
}

} // namespace mlwave
} // namespace pcl
