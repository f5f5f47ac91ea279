#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/fit_result_io.h>

#include "io/number_format.h"
#include "io/text_scanner.h"
#include "io/writer_support.h"

#include <Eigen/LU>

#include <cmath>

namespace pcl {
namespace mlwave {

using io_detail::TextScanner;

namespace {

constexpr const char* kWeightsMagic = "pcl_mlwave_fit_weights";
constexpr const char* kSimilarityMagic = "pcl_mlwave_similarity";

/** The whitespace-separated tokens of \a line. */
std::vector<std::string_view>
tokens (std::string_view line)
{
  std::vector<std::string_view> result;
  std::string_view token;
  while (io_detail::nextToken (line, token))
    result.push_back (token);
  return result;
}

/** Reads "keyword v1 .. vn" on the next content line. */
std::vector<double>
keywordNumbers (TextScanner& scanner, const char* keyword, std::size_t count)
{
  std::string_view line;
  if (!scanner.nextContentLine (line))
    throw FileError::atLine (scanner.source (), scanner.lineNumber (), std::string ("missing '") + keyword + "' line");
  const std::vector<std::string_view> parts = tokens (line);
  if (parts.empty () || parts[0] != keyword || parts.size () != count + 1)
    scanner.fail (std::string ("expected '") + keyword + "' and " + std::to_string (count) + " numbers");
  std::vector<double> values;
  for (std::size_t i = 1; i < parts.size (); ++i)
    values.push_back (io_detail::parseFiniteDouble (parts[i], scanner, keyword));
  return values;
}

void
expectFormatLine (TextScanner& scanner, const char* magic)
{
  std::string_view line;
  if (!scanner.nextContentLine (line))
    throw FileError (scanner.source (), "empty file");
  const std::vector<std::string_view> parts = tokens (line);
  if (parts.size () != 3 || parts[0] != "format" || parts[1] != magic)
    scanner.fail (std::string ("not a ") + magic + " file (expected 'format " + magic + " 1')");
  if (parts[2] != "1")
    scanner.fail ("unsupported " + std::string (magic) + " version '" + std::string (parts[2]) + "'");
}

} // namespace

std::string
formatFitWeights (const FitWeights& weights)
{
  if (weights.identity.cols () != weights.expression.cols () || weights.identity.rows () == 0 ||
      weights.expression.rows () == 0)
    throw InvalidInputError ("fit weights: identity and expression weights must have one column per coefficient");
  if (!weights.identity.allFinite () || !weights.expression.allFinite ())
    throw InvalidInputError ("fit weights contain NaN or Inf");
  std::string out = "# pcl_mlwave fitted weights: c, identity weights (m2), expression weights (m3)\nformat ";
  out += kWeightsMagic;
  out += " 1\nsize ";
  io_detail::appendNumber (out, static_cast<long long> (weights.identity.cols ()));
  out += ' ';
  io_detail::appendNumber (out, static_cast<long long> (weights.identity.rows ()));
  out += ' ';
  io_detail::appendNumber (out, static_cast<long long> (weights.expression.rows ()));
  out += '\n';
  for (Eigen::Index c = 0; c < weights.identity.cols (); ++c) {
    io_detail::appendNumber (out, static_cast<long long> (c));
    for (Eigen::Index j = 0; j < weights.identity.rows (); ++j) {
      out += ' ';
      io_detail::appendNumber (out, weights.identity (j, c));
    }
    for (Eigen::Index j = 0; j < weights.expression.rows (); ++j) {
      out += ' ';
      io_detail::appendNumber (out, weights.expression (j, c));
    }
    out += '\n';
  }
  return out;
}

FitWeights
parseFitWeights (std::string_view text, const std::string& source)
{
  io_detail::rejectEmptyText (text, source);
  TextScanner scanner (text, source);
  expectFormatLine (scanner, kWeightsMagic);
  std::string_view line;
  if (!scanner.nextContentLine (line))
    throw FileError::atLine (source, scanner.lineNumber (), "missing 'size' line");
  const std::vector<std::string_view> size = tokens (line);
  if (size.size () != 4 || size[0] != "size")
    scanner.fail ("expected 'size COEFFICIENTS IDENTITY_RANK EXPRESSION_RANK'");
  const long long n = io_detail::parseInteger (size[1], scanner, "coefficient count");
  const long long m2 = io_detail::parseInteger (size[2], scanner, "identity rank");
  const long long m3 = io_detail::parseInteger (size[3], scanner, "expression rank");
  if (n < 1 || m2 < 1 || m3 < 1 || m2 > 1000 || m3 > 1000)
    scanner.fail ("sizes must be positive (and ranks at most 1000)");
  // Every row takes at least 2 (m2 + m3 + 1) bytes: refuse counts the file cannot hold before allocating.
  if (static_cast<double> (n) * static_cast<double> (2 * (m2 + m3 + 1)) > static_cast<double> (scanner.remainder ().size ()))
    scanner.fail ("the file is too short for " + std::to_string (n) + " coefficients");
  FitWeights weights;
  weights.identity.resize (m2, n);
  weights.expression.resize (m3, n);
  for (long long c = 0; c < n; ++c) {
    if (!scanner.nextContentLine (line))
      throw FileError::atLine (source, scanner.lineNumber (), "expected " + std::to_string (n) + " coefficient rows, found " +
                                                                std::to_string (c));
    const std::vector<std::string_view> parts = tokens (line);
    if (static_cast<long long> (parts.size ()) != 1 + m2 + m3)
      scanner.fail ("expected the coefficient index and " + std::to_string (m2 + m3) + " weights");
    if (io_detail::parseInteger (parts[0], scanner, "coefficient index") != c)
      scanner.fail ("coefficient rows must be in order: expected " + std::to_string (c));
    for (long long j = 0; j < m2; ++j)
      weights.identity (j, c) = io_detail::parseFiniteDouble (parts[static_cast<std::size_t> (1 + j)], scanner, "identity weight");
    for (long long j = 0; j < m3; ++j)
      weights.expression (j, c) = io_detail::parseFiniteDouble (parts[static_cast<std::size_t> (1 + m2 + j)], scanner, "expression weight");
  }
  if (scanner.nextContentLine (line))
    scanner.fail ("unexpected content after the last coefficient");
  return weights;
}

void
saveFitWeights (const std::string& path, const FitWeights& weights)
{
  io_detail::saveOutput (path, formatFitWeights (weights));
}

FitWeights
loadFitWeights (const std::string& path)
{
  return parseFitWeights (readFileBytes (path), path);
}

std::string
formatSimilarity (const SimilarityTransform& transform)
{
  if (!(transform.scale > 0.0) || !std::isfinite (transform.scale) || !transform.rotation.allFinite () ||
      !transform.translation.allFinite ())
    throw InvalidInputError ("similarity: the scale must be positive and every number finite");
  std::string out = "# pcl_mlwave similarity, model -> scan: y = scale * rotation * x + translation\nformat ";
  out += kSimilarityMagic;
  out += " 1\n";
  const auto line = [&] (const char* keyword, std::initializer_list<double> values) {
    out += keyword;
    for (double value : values) {
      out += ' ';
      io_detail::appendNumber (out, value);
    }
    out += '\n';
  };
  const Eigen::Matrix3d& r = transform.rotation;
  line ("scale", {transform.scale});
  line ("rotation", {r (0, 0), r (0, 1), r (0, 2), r (1, 0), r (1, 1), r (1, 2), r (2, 0), r (2, 1), r (2, 2)});
  line ("translation", {transform.translation.x (), transform.translation.y (), transform.translation.z ()});
  const Eigen::Matrix4d m = transform.matrix ();
  for (int i = 0; i < 4; ++i)
    line ("matrix", {m (i, 0), m (i, 1), m (i, 2), m (i, 3)});
  return out;
}

SimilarityTransform
parseSimilarity (std::string_view text, const std::string& source)
{
  io_detail::rejectEmptyText (text, source);
  TextScanner scanner (text, source);
  expectFormatLine (scanner, kSimilarityMagic);
  SimilarityTransform transform;
  transform.scale = keywordNumbers (scanner, "scale", 1)[0];
  if (!(transform.scale > 0.0))
    scanner.fail ("the scale must be positive");
  const std::vector<double> r = keywordNumbers (scanner, "rotation", 9);
  transform.rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> (r.data ());
  if (!(transform.rotation.transpose () * transform.rotation).isApprox (Eigen::Matrix3d::Identity (), 1e-6) ||
      std::abs (transform.rotation.determinant () - 1.0) > 1e-6)
    scanner.fail ("the rotation is not orthonormal with determinant +1");
  const std::vector<double> t = keywordNumbers (scanner, "translation", 3);
  transform.translation = Eigen::Vector3d (t[0], t[1], t[2]);
  const Eigen::Matrix4d expected = transform.matrix ();
  for (int i = 0; i < 4; ++i) {
    const std::vector<double> row = keywordNumbers (scanner, "matrix", 4);
    for (int j = 0; j < 4; ++j)
      if (std::abs (row[static_cast<std::size_t> (j)] - expected (i, j)) > 1e-9 * std::max (1.0, std::abs (expected (i, j))))
        scanner.fail ("matrix row " + std::to_string (i) + " disagrees with scale, rotation and translation");
  }
  std::string_view line;
  if (scanner.nextContentLine (line))
    scanner.fail ("unexpected content after the matrix");
  return transform;
}

void
saveSimilarity (const std::string& path, const SimilarityTransform& transform)
{
  io_detail::saveOutput (path, formatSimilarity (transform));
}

SimilarityTransform
loadSimilarity (const std::string& path)
{
  return parseSimilarity (readFileBytes (path), path);
}

} // namespace mlwave
} // namespace pcl
