#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/hierarchy/grid_layout.h>
#include <pcl/mlwave/io/face_template_io.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>

#include "io/byte_reader.h"
#include "io/envelope.h"

#include <cmath>

namespace pcl {
namespace mlwave {

namespace {
using io_detail::appendLittleEndian;
using io_detail::ByteReader;

constexpr char kMagic[9] = "MLWMODEL";
constexpr std::uint32_t kMaxRank = 1024;
constexpr std::uint32_t kMaxMetadata = 1024;

void
appendFloats (std::string& out, const Eigen::MatrixXd& matrix)
{
  for (Eigen::Index i = 0; i < matrix.size (); ++i)
    appendLittleEndian<float> (out, static_cast<float> (matrix.data ()[i]));
}

Eigen::MatrixXd
readFloats (ByteReader& reader, Eigen::Index rows, Eigen::Index cols, const std::string& what)
{
  const std::size_t count = static_cast<std::size_t> (rows) * static_cast<std::size_t> (cols);
  reader.require (count * sizeof (float), what);
  Eigen::MatrixXd matrix (rows, cols);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t at = reader.offset ();
    const float value = reader.read<float> (what);
    if (!std::isfinite (value))
      reader.failAt (at, what + " entry " + std::to_string (i) + " is NaN or Inf");
    matrix.data ()[i] = value;
  }
  return matrix;
}

std::uint32_t
unitCode (LengthUnit unit)
{
  switch (unit) {
    case LengthUnit::Millimetre: return 0;
    case LengthUnit::Centimetre: return 1;
    case LengthUnit::Metre: return 2;
  }
  return 0;
}
} // namespace

std::string
formatModel (const MultilinearWaveletModel& model)
{
  const SubdivisionHierarchy& hierarchy = model.getHierarchy ();
  const GridLayout& layout = hierarchy.gridLayout ();
  std::string payload;
  appendLittleEndian<std::uint32_t> (payload, model.getBasis () == WaveletBasis::Cubic ? 1 : 0);
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (model.getWavelet ().cubicUpdateRings ()));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (layout.baseRows ()));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (layout.baseCols ()));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (layout.finestLevel ()));
  for (int value : {model.identityRank (), model.expressionRank (), model.numTrainingIdentities (),
                    model.numTrainingExpressions (), model.numCoefficients ()})
    appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (value));
  appendLittleEndian<std::uint32_t> (payload, unitCode (model.getUnit ()));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (model.getMetadata ().size ()));
  for (const auto& [key, value] : model.getMetadata ()) {
    if (key.size () > 65535)
      throw InvalidInputError ("model metadata key longer than 65535 bytes");
    appendLittleEndian<std::uint16_t> (payload, static_cast<std::uint16_t> (key.size ()));
    payload += key;
    appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (value.size ()));
    payload += value;
  }
  payload += formatFaceTemplate (model.getFaceTemplate ());
  const MultilinearWaveletModel::Coefficients& k = model.getCoefficients ();
  appendFloats (payload, k.mean);
  appendFloats (payload, k.core);
  appendFloats (payload, k.identity_mean);
  appendFloats (payload, k.expression_mean);
  appendFloats (payload, k.identity_stddev);
  appendFloats (payload, k.expression_stddev);
  return io_detail::wrapEnvelope (kMagic, kModelFormatVersion, payload);
}

MultilinearWaveletModel
parseModel (std::string_view bytes, const std::string& source)
{
  const std::string_view payload =
    io_detail::unwrapEnvelope (bytes, kMagic, kModelFormatVersion, source, "pcl_mlwave model file");
  // Read the payload in place so that errors carry offsets into the file.
  ByteReader reader (bytes.substr (0, io_detail::kEnvelopeHeaderSize + payload.size ()), source);
  reader.seek (io_detail::kEnvelopeHeaderSize);
  const std::size_t basis_at = reader.offset ();
  const std::uint32_t basis_code = reader.read<std::uint32_t> ("wavelet basis");
  if (basis_code > 1)
    reader.failAt (basis_at, "unknown wavelet basis " + std::to_string (basis_code));
  const std::uint32_t rings = reader.read<std::uint32_t> ("cubic update rings");
  const std::size_t grid_at = reader.offset ();
  const std::uint32_t base_rows = reader.read<std::uint32_t> ("base rows");
  const std::uint32_t base_cols = reader.read<std::uint32_t> ("base cols");
  const std::uint32_t levels = reader.read<std::uint32_t> ("levels");
  if (base_rows < 2 || base_cols < 2 || base_rows > 64 || base_cols > 64 ||
      levels > static_cast<std::uint32_t> (SubdivisionHierarchyFactory::kMaxLevels))
    reader.failAt (grid_at, "unsupported hierarchy: " + std::to_string (base_rows) + " x " + std::to_string (base_cols) +
                              " base grid, " + std::to_string (levels) + " levels");
  const std::size_t ranks_at = reader.offset ();
  const std::uint32_t m2 = reader.read<std::uint32_t> ("identity rank");
  const std::uint32_t m3 = reader.read<std::uint32_t> ("expression rank");
  const std::uint32_t identities = reader.read<std::uint32_t> ("training identities");
  const std::uint32_t expressions = reader.read<std::uint32_t> ("training expressions");
  const std::uint32_t n = reader.read<std::uint32_t> ("coefficient count");
  if (m2 < 1 || m3 < 1 || m2 > kMaxRank || m3 > kMaxRank || identities < 1 || expressions < 1 ||
      identities > (1u << 24) || expressions > (1u << 24))
    reader.failAt (ranks_at, "implausible ranks or training counts");
  const std::size_t unit_at = reader.offset ();
  const std::uint32_t unit_code = reader.read<std::uint32_t> ("unit");
  if (unit_code > 2)
    reader.failAt (unit_at, "unknown unit code " + std::to_string (unit_code));
  const std::size_t metadata_at = reader.offset ();
  const std::uint32_t entries = reader.read<std::uint32_t> ("metadata count");
  if (entries > kMaxMetadata || entries > reader.remaining () / 6)
    reader.failAt (metadata_at, "metadata count " + std::to_string (entries) + " exceeds the file");
  std::map<std::string, std::string> metadata;
  for (std::uint32_t e = 0; e < entries; ++e) {
    const std::uint16_t key_length = reader.read<std::uint16_t> ("metadata key length");
    const std::string key (reader.readBytes (key_length, "metadata key"));
    const std::uint32_t value_length = reader.read<std::uint32_t> ("metadata value length");
    metadata[key] = std::string (reader.readBytes (value_length, "metadata value"));
  }
  const std::size_t template_at = reader.offset ();
  std::size_t consumed = 0;
  auto face_template = std::make_shared<FaceTemplate> (
    parseFaceTemplate (bytes.substr (template_at, reader.remaining ()), source, &consumed, template_at));
  reader.seek (template_at + consumed);

  SubdivisionHierarchy::ConstPtr hierarchy;
  try {
    hierarchy = SubdivisionHierarchyFactory::regularGrid (static_cast<int> (base_rows), static_cast<int> (base_cols),
                                                          static_cast<int> (levels));
  }
  catch (const InvalidInputError& error) {
    reader.failAt (grid_at, error.what ());
  }
  if (static_cast<std::uint32_t> (hierarchy->numCoefficients ()) != n)
    reader.failAt (ranks_at + 16, "coefficient count " + std::to_string (n) + " does not match the hierarchy's " +
                                    std::to_string (hierarchy->numCoefficients ()));
  const Eigen::Index cols = n;
  MultilinearWaveletModel::Coefficients k;
  k.mean = readFloats (reader, 3, cols, "coefficient means");
  k.core = readFloats (reader, 3 * static_cast<Eigen::Index> (m2) * m3, cols, "coefficient cores");
  k.identity_mean = readFloats (reader, m2, cols, "identity weight means");
  k.expression_mean = readFloats (reader, m3, cols, "expression weight means");
  k.identity_stddev = readFloats (reader, m2, cols, "identity weight spreads");
  k.expression_stddev = readFloats (reader, m3, cols, "expression weight spreads");
  if (reader.remaining () != 0)
    reader.fail (std::to_string (reader.remaining ()) + " unexpected bytes at the end of the payload");
  try {
    MultilinearWaveletModel model (hierarchy, basis_code == 1 ? WaveletBasis::Cubic : WaveletBasis::Linear,
                                   face_template, static_cast<int> (identities), static_cast<int> (expressions),
                                   std::move (k), static_cast<int> (rings));
    model.setUnit (unit_code == 0 ? LengthUnit::Millimetre : unit_code == 1 ? LengthUnit::Centimetre : LengthUnit::Metre);
    model.setMetadata (std::move (metadata));
    return model;
  }
  catch (const InvalidInputError& error) {
    throw FileError (source, std::string ("inconsistent model: ") + error.what ());
  }
}

MultilinearWaveletModel
loadModel (const std::string& path)
{
  return parseModel (readFileBytes (path), path);
}

void
saveModel (const std::string& path, const MultilinearWaveletModel& model)
{
  const std::string bytes = formatModel (model);
  writeFileAtomically (path, isGzipPath (path) ? gzipCompress (bytes) : bytes);
}

} // namespace mlwave
} // namespace pcl
