#pragma once

#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/model/global_multilinear_model.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy.h>
#include <pcl/mlwave/wavelet/wavelet_basis.h>

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The three models the paper compares (section 6.1). */
enum class QualityModel { MultilinearWavelet, GlobalMultilinear, LocalWaveletPca };

/** \brief "multilinear wavelet", "global multilinear" or "local wavelet PCA". */
std::string
toString (QualityModel model);

/** \brief How random weights are drawn for specificity: N(mean, spread^2) per weight, or uniform in the
  * box mean +- k spread. */
enum class WeightPrior { Gaussian, Box };

/** \brief "gaussian" or "box". */
std::string
toString (WeightPrior prior);

/** \brief Parses "gaussian" or "box"; throws InvalidInputError otherwise. */
WeightPrior
parseWeightPrior (const std::string& text);

/** \brief What evaluateModelQuality runs. */
struct QualityOptions
{
  std::vector<QualityModel> models {QualityModel::MultilinearWavelet, QualityModel::GlobalMultilinear,
                                    QualityModel::LocalWaveletPca};
  /** The multilinear wavelet model's per-coefficient ranks (the paper's 3 and 3). */
  int mlw_identity_rank = 3;
  int mlw_expression_rank = 3;
  /** Wavelet of the two wavelet models. */
  WaveletBasis basis = WaveletBasis::Linear;
  /** The global model's truncation (default: 98 % of each mode's variance). Leave-one-out models keep the
    * ranks chosen on the full database. */
  GlobalMultilinearOptions global;
  /** Identities 0 .. held_out_identities - 1 are left out in turn (0 skips generalization). */
  int held_out_identities = 10;
  /** Random faces per model for specificity (0 skips it). */
  int specificity_samples = 100;
  WeightPrior prior = WeightPrior::Gaussian;
  /** Box half-width in training spreads: the box prior for sampling and for the box-constrained projection. */
  double box_k = 1.0;
  int als_iterations = 20;
  std::uint64_t seed = 2014;
  /** Worker threads; 0 = all cores. */
  unsigned threads = 0;
  /** When set, the global and local PCA models trained on the whole database are saved there
    * (global_multilinear.mlwg, local_wavelet_pca.mlwl); their file sizes are reported either way. */
  std::string model_directory;
  /** Receives one line per step (training, each held-out identity, ...); may be empty. */
  std::function<void (const std::string&)> log;
};

/** \brief A cumulative variance curve of one mode: entry k = share kept by k + 1 components. */
struct CompactnessCurve
{
  std::string mode;  ///< "identity", "expression" or "pca"
  Eigen::VectorXd cumulative;
  int rank = 0;      ///< the components the model keeps
};

/** \brief Per-face reconstruction errors of held-out identities (mean per-vertex distance, mm). */
struct GeneralizationResult
{
  bool available = false;
  double mean_mm = 0.0;    ///< over all held-out faces
  double stddev_mm = 0.0;  ///< spread over the faces
  double max_mm = 0.0;     ///< the worst face
  std::vector<double> per_identity_mm;  ///< mean over each held-out identity's faces
};

/** \brief Distances (mm) of random model faces to their nearest training face. */
struct SpecificityResult
{
  bool available = false;
  int samples = 0;
  double mean_mm = 0.0;
  double stddev_mm = 0.0;
};

/** \brief The quality of one model. */
struct ModelQuality
{
  QualityModel model = QualityModel::MultilinearWavelet;
  std::string truncation;            ///< e.g. "m2 = 3, m3 = 3 per coefficient"
  Eigen::Index weights_per_face = 0;  ///< the parameters a fitter estimates for one face
  double training_seconds = 0.0;     ///< training on the whole database
  std::size_t file_bytes = 0;        ///< size of its model file (0 where this build has no format for it)
  std::vector<CompactnessCurve> compactness;
  /** Leave-one-identity-out reconstructions:
    * - shape: each face alone, all weights free (multilinear models: alternating least squares from the
    *   known expression's training weights; local PCA: projection onto the known expression's model);
    * - identity: one identity code for all faces of the held-out subject, expression weights fixed to the
    *   training weights of the known expressions (not defined for local PCA, which has no identity code
    *   shared across expressions);
    * - box: as shape, with every weight kept within the prior box mean +- box_k spread. */
  GeneralizationResult shape;
  GeneralizationResult identity;
  GeneralizationResult box;
  SpecificityResult specificity;
};

/** \brief The quality of every model evaluated on one database. */
struct QualityReport
{
  int identities = 0;
  int expressions = 0;
  Eigen::Index vertices = 0;
  Eigen::Index unmasked_vertices = 0;
  int held_out_identities = 0;
  int specificity_samples = 0;
  WeightPrior prior = WeightPrior::Gaussian;
  double box_k = 1.0;
  double seconds = 0.0;
  std::vector<ModelQuality> models;
};

/** \brief Trains the requested models on the database and measures compactness, generalization (leave one
  * identity out) and specificity; errors are mean per-vertex distances in the database's unit (mm) over
  * the template's unmasked vertices.
  *
  * \param[in,out] grid_shapes the database in the trainer layout (rows = row-major grid vertices, column
  *   3 * (i * expressions + e) + k). Leave-one-out reorders its identities in place (so that no copy of the
  *   data is made) and restores the original order before returning.
  * \param[in] hierarchy the grid hierarchy of the two wavelet models (its finest grid is the template's).
  * Throws InvalidInputError for inconsistent sizes or options.
  */
QualityReport
evaluateModelQuality (Eigen::MatrixXd& grid_shapes, int identities, int expressions,
                      const SubdivisionHierarchy::ConstPtr& hierarchy, const FaceTemplate::ConstPtr& face_template,
                      const QualityOptions& options);

/** \brief The report as a Markdown table (one row per model) with a short description of the protocol. */
std::string
formatQualityMarkdown (const QualityReport& report);

/** \brief The report as CSV: a header line, then one line per model. */
std::string
formatQualityCsv (const QualityReport& report);

/** \brief Every compactness curve as CSV: model, mode, components, cumulative fraction. */
std::string
formatCompactnessCsv (const QualityReport& report);

} // namespace mlwave
} // namespace pcl
