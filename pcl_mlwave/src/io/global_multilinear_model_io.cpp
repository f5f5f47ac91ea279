#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/global_multilinear_model_io.h>

#include "io/envelope.h"
#include "io/model_file_support.h"

namespace pcl {
namespace mlwave {

namespace {
using namespace io_detail;

constexpr char kMagic[9] = "MLWGLOBL";
const std::string kWhat = "global multilinear model";
/** Bases are orthonormal in double; float32 storage rounds each entry by ~6e-8 relative. */
constexpr double kOrthonormalityTolerance = 1e-4;

/** Reads a spectrum: finite (readFloats), non-negative and non-increasing. */
Eigen::VectorXd
readSpectrum (ByteReader& reader, Eigen::Index size, const std::string& what)
{
  const std::size_t at = reader.offset ();
  Eigen::VectorXd values;
  readFloats (reader, size, 1, values, what);
  for (Eigen::Index k = 0; k < size; ++k)
    if (values[k] < 0.0 || (k > 0 && values[k] > values[k - 1]))
      reader.failAt (at + 4 * static_cast<std::size_t> (k), what + " value " + std::to_string (k) +
                                                                 " is negative or larger than its predecessor");
  return values;
}

GlobalMultilinearModel::WeightStatistics
readStatistics (ByteReader& reader, Eigen::Index rank, const std::string& what)
{
  GlobalMultilinearModel::WeightStatistics statistics;
  readFloats (reader, rank, 1, statistics.mean, what + " weight means");
  const std::size_t at = reader.offset ();
  readFloats (reader, rank, 1, statistics.stddev, what + " weight spreads");
  for (Eigen::Index k = 0; k < rank; ++k)
    if (statistics.stddev[k] < 0.0)
      reader.failAt (at + 4 * static_cast<std::size_t> (k), what + " weight spread " + std::to_string (k) + " is negative");
  return statistics;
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
formatGlobalMultilinearModel (const GlobalMultilinearModel& model)
{
  const MultilinearModel& tensor = model.getTensor ();
  std::string payload = formatFaceTemplate (model.getFaceTemplate ());
  const std::size_t floats = static_cast<std::size_t> (tensor.getMean ().size () + tensor.getCore ().size () +
                                                       tensor.getIdentityBasis ().size () +
                                                       tensor.getExpressionBasis ().size ()) +
                             2 * static_cast<std::size_t> (model.identityRank () + model.expressionRank ()) +
                             static_cast<std::size_t> (model.numTrainingIdentities () + model.numTrainingExpressions ());
  payload.reserve (payload.size () + 20 + 4 * floats + 256);
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (model.numTrainingIdentities ()));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (model.numTrainingExpressions ()));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (model.identityRank ()));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (model.expressionRank ()));
  appendLittleEndian<std::uint32_t> (payload, unitCode (model.getUnit ()));
  appendFloats (payload, tensor.getMean (), "global model mean");
  appendFloats (payload, tensor.getCore (), "global model core");
  appendFloats (payload, tensor.getIdentityBasis (), "global model identity basis");
  appendFloats (payload, tensor.getExpressionBasis (), "global model expression basis");
  appendFloats (payload, model.getIdentityStatistics ().mean, "global model identity weight means");
  appendFloats (payload, model.getIdentityStatistics ().stddev, "global model identity weight spreads");
  appendFloats (payload, model.getExpressionStatistics ().mean, "global model expression weight means");
  appendFloats (payload, model.getExpressionStatistics ().stddev, "global model expression weight spreads");
  appendFloats (payload, model.getSpectra ().identity, "global model identity spectrum");
  appendFloats (payload, model.getSpectra ().expression, "global model expression spectrum");
  appendMetadata (payload, model.getMetadata ());
  return wrapEnvelope (kMagic, kGlobalMultilinearModelFormatVersion, payload);
}

GlobalMultilinearModel
parseGlobalMultilinearModel (std::string_view bytes, const std::string& source)
{
  const std::string_view payload = unwrapEnvelope (bytes, kMagic, kGlobalMultilinearModelFormatVersion, source, kWhat);
  const std::string_view body = bytes.substr (0, kEnvelopeHeaderSize + payload.size ());
  // Read with bounds checks although the checksum matched: a CRC is no proof of sense.
  ByteReader reader (body, source);
  reader.seek (kEnvelopeHeaderSize);
  auto face_template = std::make_shared<FaceTemplate> (readEmbeddedTemplate (reader, body, 0));
  const std::uint32_t identities = readCount (reader, "identity count", 1, std::numeric_limits<std::int32_t>::max ());
  const std::uint32_t expressions = readCount (reader, "expression count", 1, std::numeric_limits<std::int32_t>::max ());
  const std::uint32_t m2 = readCount (reader, "identity rank", 1, identities);
  const std::uint32_t m3 = readCount (reader, "expression rank", 1, expressions);
  const LengthUnit unit = readUnit (reader);

  const Eigen::Index d1 = 3 * face_template->numVertices ();
  const Eigen::Index m23 = static_cast<Eigen::Index> (m2) * m3;
  // The largest arrays the ranks announce must be there before the first allocation (readFloats checks
  // each array again before it allocates).
  requireFloats (reader, static_cast<std::uint64_t> (d1), 1 + static_cast<std::uint64_t> (m23), "mean and core");
  Eigen::VectorXd mean;
  Eigen::MatrixXd core, u2, u3;
  readFloats (reader, d1, 1, mean, "mean");
  readFloats (reader, d1, m23, core, "core");
  const std::size_t u2_at = reader.offset ();
  readFloats (reader, identities, m2, u2, "identity basis");
  requireOrthonormalColumns (reader, u2_at, u2, kOrthonormalityTolerance, "identity basis");
  const std::size_t u3_at = reader.offset ();
  readFloats (reader, expressions, m3, u3, "expression basis");
  requireOrthonormalColumns (reader, u3_at, u3, kOrthonormalityTolerance, "expression basis");
  GlobalMultilinearModel::WeightStatistics identity_statistics = readStatistics (reader, m2, "identity");
  GlobalMultilinearModel::WeightStatistics expression_statistics = readStatistics (reader, m3, "expression");
  ModeSpectra spectra;
  spectra.identity = readSpectrum (reader, identities, "identity spectrum");
  spectra.expression = readSpectrum (reader, expressions, "expression spectrum");
  std::map<std::string, std::string> metadata = readMetadata (reader);
  if (reader.remaining () != 0)
    reader.fail (std::to_string (reader.remaining ()) + " unexpected bytes at the end of the payload");

  try {
    GlobalMultilinearModel model (std::move (face_template),
                                  MultilinearModel (std::move (mean), std::move (core), std::move (u2), std::move (u3)),
                                  std::move (spectra), std::move (identity_statistics), std::move (expression_statistics));
    model.setUnit (unit);
    model.setMetadata (std::move (metadata));
    return model;
  }
  catch (const InvalidInputError& error) {
    throw FileError (source, error.what ());  // unreachable after the checks above; kept to honour the contract
  }
}

GlobalMultilinearModel
loadGlobalMultilinearModel (const std::string& path)
{
  return parseGlobalMultilinearModel (readFileBytes (path), path);
}

void
saveGlobalMultilinearModel (const std::string& path, const GlobalMultilinearModel& model)
{
  const std::string bytes = formatGlobalMultilinearModel (model);
  writeFileAtomically (path, isGzipPath (path) ? gzipCompress (bytes) : bytes);
}

} // namespace mlwave
} // namespace pcl
