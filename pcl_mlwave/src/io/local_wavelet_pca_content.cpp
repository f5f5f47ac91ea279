#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/local_wavelet_pca_io.h>

#include "io/envelope.h"
#include "io/model_file_support.h"

#include <algorithm>
#include <unordered_set>

namespace pcl {
namespace mlwave {

namespace {
using namespace io_detail;

constexpr char kMagic[9] = "MLWLOPCA";
const std::string kWhat = "local wavelet PCA";
constexpr int kMaxLevels = 10;           // SubdivisionHierarchyFactory::kMaxLevels
constexpr int kMaxCubicRings = 4;        // LiftingWavelet::kMaxCubicUpdateRings
constexpr double kOrthonormalityTolerance = 1e-4;

/** (base - 1) * 2^levels + 1, or 0 when it does not fit 32 bits. */
std::uint64_t
refinedSize (std::uint64_t base, int levels)
{
  const std::uint64_t size = (base - 1) * (std::uint64_t (1) << levels) + 1;
  return size > std::numeric_limits<std::uint32_t>::max () ? 0 : size;
}

/** The largest deviation of C^T C from the identity over the coefficients of \a components (9 x n), and
  * the coefficient where it occurs. */
double
orthonormalityError (const Eigen::MatrixXd& components, Eigen::Index& worst)
{
  double error = 0.0;
  worst = 0;
  for (Eigen::Index c = 0; c < components.cols (); ++c) {
    const Eigen::Map<const Eigen::Matrix3d> m (components.col (c).data ());
    const double e = ((m.transpose () * m) - Eigen::Matrix3d::Identity ()).cwiseAbs ().maxCoeff ();
    if (e > error) {
      error = e;
      worst = c;
    }
  }
  return error;
}

void
validateContent (const LocalWaveletPcaContent& content)
{
  const GridSize& grid = content.face_template.grid ();
  if (content.base_rows < 2 || content.base_cols < 2 || content.levels < 0 || content.levels > kMaxLevels ||
      refinedSize (static_cast<std::uint64_t> (content.base_rows), content.levels) != static_cast<std::uint64_t> (grid.rows) ||
      refinedSize (static_cast<std::uint64_t> (content.base_cols), content.levels) != static_cast<std::uint64_t> (grid.cols))
    throw InvalidInputError ("local wavelet PCA grid " + std::to_string (content.base_rows) + " x " +
                             std::to_string (content.base_cols) + " refined " + std::to_string (content.levels) +
                             " times does not give the template grid " + std::to_string (grid.rows) + " x " +
                             std::to_string (grid.cols));
  if (content.cubic_update_rings < 0 || content.cubic_update_rings > kMaxCubicRings)
    throw InvalidInputError ("cubic update rings " + std::to_string (content.cubic_update_rings) + " outside [0, 4]");
  if (content.num_identities < 1 || content.expressions.empty () ||
      content.expression_labels.size () != content.expressions.size ())
    throw InvalidInputError ("local wavelet PCA needs identities, expressions and one label per expression");
  std::unordered_set<std::string> labels (content.expression_labels.begin (), content.expression_labels.end ());
  if (labels.size () != content.expression_labels.size ())
    throw InvalidInputError ("local wavelet PCA expression labels are not unique");
  const Eigen::Index n = content.face_template.numVertices ();
  for (const CoefficientPca& pca : content.expressions) {
    if (pca.mean.cols () != n || pca.components.rows () != 9 || pca.components.cols () != n || pca.stddev.cols () != n)
      throw InvalidInputError ("local wavelet PCA expression does not have " + std::to_string (n) + " coefficients");
    Eigen::Index worst;
    if (orthonormalityError (pca.components, worst) > kOrthonormalityTolerance)
      throw InvalidInputError ("local wavelet PCA components of coefficient " + std::to_string (worst) +
                               " are not orthonormal");
    if ((pca.stddev.array () < 0.0).any ())
      throw InvalidInputError ("local wavelet PCA has a negative spread");
  }
}

std::uint32_t
readCount (ByteReader& reader, const std::string& what, std::uint32_t low, std::uint32_t high)
{
  const std::size_t at = reader.offset ();
  const std::uint32_t value = reader.read<std::uint32_t> (what);
  if (value < low || value > high)
    reader.failAt (at, what + " " + std::to_string (value) + " outside [" + std::to_string (low) + ", " +
                         std::to_string (high) + "]");
  return value;
}
} // namespace

std::string
formatLocalWaveletPcaContent (const LocalWaveletPcaContent& content)
{
  validateContent (content);
  std::string payload = formatFaceTemplate (content.face_template);
  const std::size_t n = static_cast<std::size_t> (content.face_template.numVertices ());
  payload.reserve (payload.size () + 64 + content.expressions.size () * (260 + 60 * n) + 256);
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (content.base_rows));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (content.base_cols));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (content.levels));
  appendLittleEndian<std::uint32_t> (payload, content.basis == WaveletBasis::Cubic ? 1u : 0u);
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (content.cubic_update_rings));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (content.num_identities));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (content.expressions.size ()));
  appendLittleEndian<std::uint32_t> (payload, unitCode (content.unit));
  for (const std::string& label : content.expression_labels)
    appendName (payload, label, "expression label");
  for (const CoefficientPca& pca : content.expressions) {
    appendFloats (payload, pca.mean, "local wavelet PCA means");
    appendFloats (payload, pca.components, "local wavelet PCA components");
    appendFloats (payload, pca.stddev, "local wavelet PCA spreads");
  }
  appendMetadata (payload, content.metadata);
  return wrapEnvelope (kMagic, kLocalWaveletPcaFormatVersion, payload);
}

LocalWaveletPcaContent
parseLocalWaveletPcaContent (std::string_view bytes, const std::string& source)
{
  const std::string_view payload = unwrapEnvelope (bytes, kMagic, kLocalWaveletPcaFormatVersion, source, kWhat);
  const std::string_view body = bytes.substr (0, kEnvelopeHeaderSize + payload.size ());
  ByteReader reader (body, source);
  reader.seek (kEnvelopeHeaderSize);
  LocalWaveletPcaContent content;
  content.face_template = readEmbeddedTemplate (reader, body, 0);
  const GridSize grid = content.face_template.grid ();

  const std::size_t grid_at = reader.offset ();
  content.base_rows = static_cast<int> (readCount (reader, "base grid rows", 2, static_cast<std::uint32_t> (grid.rows)));
  content.base_cols = static_cast<int> (readCount (reader, "base grid cols", 2, static_cast<std::uint32_t> (grid.cols)));
  content.levels = static_cast<int> (readCount (reader, "refinement levels", 0, kMaxLevels));
  if (refinedSize (static_cast<std::uint64_t> (content.base_rows), content.levels) != static_cast<std::uint64_t> (grid.rows) ||
      refinedSize (static_cast<std::uint64_t> (content.base_cols), content.levels) != static_cast<std::uint64_t> (grid.cols))
    reader.failAt (grid_at, "a " + std::to_string (content.base_rows) + " x " + std::to_string (content.base_cols) +
                              " grid refined " + std::to_string (content.levels) + " times is not the template's " +
                              std::to_string (grid.rows) + " x " + std::to_string (grid.cols) + " grid");
  content.basis = readCount (reader, "wavelet basis", 0, 1) == 1 ? WaveletBasis::Cubic : WaveletBasis::Linear;
  content.cubic_update_rings = static_cast<int> (readCount (reader, "cubic update rings", 0, kMaxCubicRings));
  content.num_identities =
    static_cast<int> (readCount (reader, "identity count", 1, std::numeric_limits<std::int32_t>::max ()));
  const std::size_t expressions_at = reader.offset ();
  const std::uint32_t expressions = readCount (reader, "expression count", 1, std::numeric_limits<std::int32_t>::max ());
  content.unit = readUnit (reader);

  const Eigen::Index n = content.face_template.numVertices ();
  // Each expression needs a label (3 bytes at least) and 15 n float32 values.
  const std::uint64_t per_expression = 3 + 60 * static_cast<std::uint64_t> (n);
  if (expressions > reader.remaining () / per_expression)
    reader.failAt (expressions_at, "expression count " + std::to_string (expressions) + " exceeds the payload");
  std::unordered_set<std::string> seen;
  for (std::uint32_t e = 0; e < expressions; ++e) {
    const std::size_t at = reader.offset ();
    std::string label = readName (reader, "expression label");
    if (!seen.insert (label).second)
      reader.failAt (at, "duplicate expression label '" + label + "'");
    content.expression_labels.push_back (std::move (label));
  }
  content.expressions.resize (expressions);
  for (std::uint32_t e = 0; e < expressions; ++e) {
    CoefficientPca& pca = content.expressions[e];
    const std::string& label = content.expression_labels[e];
    readFloats (reader, 3, n, pca.mean, "means of expression '" + label + "'");
    const std::size_t components_at = reader.offset ();
    readFloats (reader, 9, n, pca.components, "components of expression '" + label + "'");
    Eigen::Index worst;
    if (orthonormalityError (pca.components, worst) > kOrthonormalityTolerance)
      reader.failAt (components_at + 36 * static_cast<std::size_t> (worst),
                     "components of coefficient " + std::to_string (worst) + " of expression '" + label +
                       "' are not orthonormal");
    const std::size_t stddev_at = reader.offset ();
    readFloats (reader, 3, n, pca.stddev, "spreads of expression '" + label + "'");
    for (Eigen::Index k = 0; k < pca.stddev.size (); ++k)
      if (pca.stddev.data ()[k] < 0.0)
        reader.failAt (stddev_at + 4 * static_cast<std::size_t> (k), "negative spread in expression '" + label + "'");
  }
  content.metadata = readMetadata (reader);
  if (reader.remaining () != 0)
    reader.fail (std::to_string (reader.remaining ()) + " unexpected bytes at the end of the payload");
  return content;
}

} // namespace mlwave
} // namespace pcl
