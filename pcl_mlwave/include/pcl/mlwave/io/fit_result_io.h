#pragma once

#include <pcl/mlwave/common/similarity_transform.h>

#include <Eigen/Core>

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Per-coefficient fitted weights: identity (m2 x n) and expression (m3 x n). */
struct FitWeights
{
  Eigen::MatrixXd identity;
  Eigen::MatrixXd expression;
};

/** \brief The weights file: a header, then one row per coefficient "c w2_0 .. w2_{m2-1} w3_0 .. w3_{m3-1}",
  * numbers printed exactly (shortest round-trip text). Throws InvalidInputError for mismatched sizes or
  * non-finite weights. */
std::string
formatFitWeights (const FitWeights& weights);

/** \brief Reads formatFitWeights' text; every problem is a FileError naming \a source and the line. */
FitWeights
parseFitWeights (std::string_view text, const std::string& source);

/** \brief Writes atomically (gzip-compressed when \a path ends in ".gz"). */
void
saveFitWeights (const std::string& path, const FitWeights& weights);
FitWeights
loadFitWeights (const std::string& path);

/** \brief The similarity file (model -> scan, y = scale R x + t): scale, rotation (row-major), translation
  * and the 4 x 4 matrix for tools that only want that; exact numbers. */
std::string
formatSimilarity (const SimilarityTransform& transform);

/** \brief Reads formatSimilarity's text; the rotation must be orthonormal with det +1 (1e-6) and the scale
  * positive, otherwise FileError. The matrix lines are checked against the parts. */
SimilarityTransform
parseSimilarity (std::string_view text, const std::string& source);

void
saveSimilarity (const std::string& path, const SimilarityTransform& transform);
SimilarityTransform
loadSimilarity (const std::string& path);

} // namespace mlwave
} // namespace pcl
