#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/face_template_io.h>
#include <pcl/mlwave/io/file_bytes.h>

#include "io/byte_reader.h"
#include "io/envelope.h"

#include <zlib.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_set>

namespace pcl {
namespace mlwave {

namespace {
using io_detail::appendLittleEndian;
using io_detail::ByteReader;

constexpr char kMagic[9] = "MLWFTMPL";
constexpr std::size_t kMaxNameLength = 255;

void
appendName (std::string& out, const std::string& name)
{
  if (name.empty () || name.size () > kMaxNameLength)
    throw InvalidInputError ("face template names need 1 to 255 bytes: '" + name + "'");
  appendLittleEndian<std::uint16_t> (out, static_cast<std::uint16_t> (name.size ()));
  out += name;
}

void
appendBits (std::string& out, const std::vector<std::uint8_t>& flags)
{
  std::string packed ((flags.size () + 7) / 8, '\0');
  for (std::size_t i = 0; i < flags.size (); ++i)
    if (flags[i])
      packed[i / 8] = static_cast<char> (packed[i / 8] | (1 << (i % 8)));
  out += packed;
}

std::string
readName (ByteReader& reader, const std::string& what, std::unordered_set<std::string>& seen)
{
  const std::size_t at = reader.offset ();
  const std::uint16_t length = reader.read<std::uint16_t> (what + " name length");
  if (length == 0 || length > kMaxNameLength)
    reader.failAt (at, what + " name length " + std::to_string (length) + " outside [1, 255]");
  const std::string_view name = reader.readBytes (length, what + " name");
  for (char c : name)
    if (static_cast<unsigned char> (c) < 0x20 || c == 0x7f)
      reader.failAt (at + 2, what + " name contains a control character");
  if (!seen.emplace (name).second)
    reader.failAt (at, "duplicate " + what + " name '" + std::string (name) + "'");
  return std::string (name);
}

/** Reads \a count flags packed as bits; padding bits must be zero so that every template has one encoding. */
std::vector<std::uint8_t>
readBits (ByteReader& reader, std::size_t count, const std::string& what)
{
  const std::size_t at = reader.offset ();
  const std::string_view packed = reader.readBytes ((count + 7) / 8, what);
  std::vector<std::uint8_t> flags (count);
  for (std::size_t i = 0; i < count; ++i)
    flags[i] = (static_cast<unsigned char> (packed[i / 8]) >> (i % 8)) & 1u;
  if (count % 8 != 0 && (static_cast<unsigned char> (packed.back ()) >> (count % 8)) != 0)
    reader.failAt (at + packed.size () - 1, what + ": padding bits are not zero");
  return flags;
}

FaceTemplate
parseChecked (std::string_view bytes, const std::string& source, std::size_t* consumed)
{
  const std::string_view payload =
    io_detail::unwrapEnvelope (bytes, kMagic, kFaceTemplateFormatVersion, source, "face template", consumed);
  const std::size_t body_size = io_detail::kEnvelopeHeaderSize + payload.size ();

  // The payload, read with bounds checks although the checksum matched: a CRC is no proof of sense.
  ByteReader reader (bytes.substr (0, body_size), source);
  reader.seek (io_detail::kEnvelopeHeaderSize);
  const std::uint32_t rows = reader.read<std::uint32_t> ("grid rows");
  const std::uint32_t cols = reader.read<std::uint32_t> ("grid cols");
  if (rows < 2 || cols < 2 || static_cast<std::uint64_t> (rows) * cols > std::numeric_limits<int>::max ())
    reader.failAt (io_detail::kEnvelopeHeaderSize, "grid of " + std::to_string (rows) + " x " + std::to_string (cols) +
                                    " vertices is not supported");
  const GridSize grid {static_cast<int> (rows), static_cast<int> (cols)};
  const std::size_t n = static_cast<std::size_t> (grid.numVertices ());
  reader.require (n * 3 * sizeof (double), "neutral geometry");
  Eigen::Matrix3Xd neutral (3, static_cast<Eigen::Index> (n));
  for (std::size_t g = 0; g < n; ++g)
    for (int k = 0; k < 3; ++k) {
      const std::size_t at = reader.offset ();
      const double value = reader.read<double> ("neutral coordinate");
      if (!std::isfinite (value))
        reader.failAt (at, "neutral vertex " + std::to_string (g) + " has a NaN or Inf coordinate");
      neutral (k, static_cast<Eigen::Index> (g)) = value;
    }
  const std::vector<std::uint8_t> mask = readBits (reader, n, "mask");

  std::unordered_set<std::string> landmark_names, region_names;
  std::vector<GridLandmark> landmarks;
  const std::size_t landmarks_at = reader.offset ();
  const std::uint32_t num_landmarks = reader.read<std::uint32_t> ("landmark count");
  constexpr std::size_t kSmallestLandmark = 2 + 1 + 4 + 12;
  if (num_landmarks > reader.remaining () / kSmallestLandmark)
    reader.failAt (landmarks_at, "landmark count " + std::to_string (num_landmarks) + " exceeds the payload");
  for (std::uint32_t l = 0; l < num_landmarks; ++l) {
    GridLandmark landmark;
    landmark.name = readName (reader, "landmark", landmark_names);
    const std::size_t count_at = reader.offset ();
    const std::uint32_t count = reader.read<std::uint32_t> ("landmark weight count");
    if (count == 0 || count > reader.remaining () / 12)
      reader.failAt (count_at, "landmark '" + landmark.name + "' weight count " + std::to_string (count) +
                                   " is zero or exceeds the payload");
    landmark.weights.resize (count);
    for (GridWeight& w : landmark.weights) {
      const std::size_t at = reader.offset ();
      const std::uint32_t vertex = reader.read<std::uint32_t> ("landmark vertex");
      w.weight = reader.read<double> ("landmark weight");
      if (vertex >= n)
        reader.failAt (at, "landmark '" + landmark.name + "' uses grid vertex " + std::to_string (vertex) + " of " +
                               std::to_string (n));
      if (!std::isfinite (w.weight))
        reader.failAt (at + 4, "landmark '" + landmark.name + "' has a NaN or Inf weight");
      w.vertex = static_cast<int> (vertex);
    }
    landmarks.push_back (std::move (landmark));
  }

  std::vector<GridRegion> regions;
  const std::size_t regions_at = reader.offset ();
  const std::uint32_t num_regions = reader.read<std::uint32_t> ("region count");
  const std::size_t smallest_region = 2 + 1 + (n + 7) / 8;
  if (num_regions > reader.remaining () / smallest_region)
    reader.failAt (regions_at, "region count " + std::to_string (num_regions) + " exceeds the payload");
  for (std::uint32_t r = 0; r < num_regions; ++r) {
    GridRegion region;
    region.name = readName (reader, "region", region_names);
    const std::vector<std::uint8_t> members = readBits (reader, n, "region '" + region.name + "'");
    for (std::size_t g = 0; g < n; ++g)
      if (members[g])
        region.vertices.push_back (static_cast<int> (g));
    regions.push_back (std::move (region));
  }
  if (reader.remaining () != 0)
    reader.fail (std::to_string (reader.remaining ()) + " unexpected bytes at the end of the payload");

  try {
    FaceTemplate result (grid, neutral, mask);
    for (const GridLandmark& landmark : landmarks)
      result.addLandmark (landmark.name, landmark.weights);
    for (GridRegion& region : regions)
      result.setRegion (region.name, std::move (region.vertices));
    return result;  // unwrapEnvelope has set *consumed
  }
  catch (const InvalidInputError& error) {
    throw FileError (source, error.what ());  // unreachable after the checks above; kept to honour the contract
  }
}
} // namespace

std::string
formatFaceTemplate (const FaceTemplate& face_template)
{
  const GridSize& grid = face_template.grid ();
  grid.validate ();
  std::string payload;
  const std::size_t n = static_cast<std::size_t> (face_template.numVertices ());
  payload.reserve (8 + n * 24 + (n + 7) / 8 * (1 + face_template.regions ().size ()) + 64 * face_template.landmarks ().size ());
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (grid.rows));
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (grid.cols));
  const Eigen::Matrix3Xd& neutral = face_template.neutral ();
  for (Eigen::Index g = 0; g < neutral.cols (); ++g)
    for (int k = 0; k < 3; ++k)
      appendLittleEndian<double> (payload, neutral (k, g));
  appendBits (payload, face_template.mask ());
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (face_template.landmarks ().size ()));
  for (const GridLandmark& landmark : face_template.landmarks ()) {
    appendName (payload, landmark.name);
    appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (landmark.weights.size ()));
    for (const GridWeight& w : landmark.weights) {
      appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (w.vertex));
      appendLittleEndian<double> (payload, w.weight);
    }
  }
  appendLittleEndian<std::uint32_t> (payload, static_cast<std::uint32_t> (face_template.regions ().size ()));
  for (const GridRegion& region : face_template.regions ()) {
    appendName (payload, region.name);
    std::vector<std::uint8_t> members (n, 0);
    for (int g : region.vertices)
      members[static_cast<std::size_t> (g)] = 1;
    appendBits (payload, members);
  }

  return io_detail::wrapEnvelope (kMagic, kFaceTemplateFormatVersion, payload);
}

FaceTemplate
parseFaceTemplate (std::string_view bytes, const std::string& source, std::size_t* consumed, std::size_t base_offset)
{
  try {
    return parseChecked (bytes, source, consumed);
  }
  catch (const FileError& error) {
    if (base_offset == 0 || error.getLocationKind () != FileError::Location::ByteOffset)
      throw;
    throw FileError::atByte (error.getFile (), base_offset + error.getLocation (), error.getMessage ());
  }
}

FaceTemplate
loadFaceTemplate (const std::string& path)
{
  return parseFaceTemplate (readFileBytes (path), path);
}

void
saveFaceTemplate (const std::string& path, const FaceTemplate& face_template)
{
  const std::string blob = formatFaceTemplate (face_template);
  writeFileAtomically (path, isGzipPath (path) ? gzipCompress (blob) : blob);
}

} // namespace mlwave
} // namespace pcl
