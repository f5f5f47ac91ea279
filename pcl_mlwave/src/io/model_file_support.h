#pragma once
// Pieces shared by the model files (envelope.h family): float32 arrays, names, the unit, the metadata
// table and the embedded face template. Readers check every count against the bytes left first.

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/io/face_template_io.h>
#include <pcl/mlwave/common/units.h>

#include "io/byte_reader.h"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <unordered_set>

namespace pcl {
namespace mlwave {
namespace io_detail {

constexpr std::size_t kMaxModelNameLength = 255;

/** Appends every entry of \a values as float32; throws InvalidInputError (naming \a what) for a value
  * that is not finite or does not fit a float, which the reader would refuse. */
template <typename Derived> void
appendFloats (std::string& out, const Eigen::DenseBase<Derived>& values, const std::string& what)
{
  const Eigen::Index size = values.size ();
  const std::size_t start = out.size ();
  out.resize (start + static_cast<std::size_t> (size) * 4);
  char* dst = &out[start];
  // Column-major traversal, the memory order of the matrices stored.
  const typename Derived::PlainObject plain = values;
  for (Eigen::Index k = 0; k < size; ++k) {
    const double value = plain.data ()[k];
    if (!std::isfinite (value) || std::abs (value) > static_cast<double> (std::numeric_limits<float>::max ()))
      throw InvalidInputError (what + " holds a value that float32 cannot store: " + std::to_string (value));
    float single = static_cast<float> (value);
    if (!kHostIsLittleEndian)
      single = byteSwapped (single);
    std::memcpy (dst + 4 * k, &single, 4);
  }
}

/** rows * cols * 4 bytes must be left; checked with 64-bit arithmetic that cannot overflow. */
inline void
requireFloats (const ByteReader& reader, std::uint64_t rows, std::uint64_t cols, const std::string& what)
{
  if (rows != 0 && cols > reader.remaining () / 4 / rows)
    reader.fail ("truncated: " + what + " needs " + std::to_string (rows) + " x " + std::to_string (cols) +
                 " float32 values, " + std::to_string (reader.remaining ()) + " bytes left");
}

/** Reads \a count float32 values into \a values (resized to \a rows x \a cols first); fails at the byte of a
  * NaN or Inf; the size is checked against the bytes left before anything is allocated. */
template <typename Matrix> void
readFloats (ByteReader& reader, Eigen::Index rows, Eigen::Index cols, Matrix& values, const std::string& what)
{
  requireFloats (reader, static_cast<std::uint64_t> (rows), static_cast<std::uint64_t> (cols), what);
  const std::size_t count = static_cast<std::size_t> (rows) * static_cast<std::size_t> (cols);
  const std::size_t start = reader.offset ();
  const std::string_view bytes = reader.readBytes (count * 4, what);
  values.resize (rows, cols);
  for (std::size_t k = 0; k < count; ++k) {
    float single;
    std::memcpy (&single, bytes.data () + 4 * k, 4);
    if (!kHostIsLittleEndian)
      single = byteSwapped (single);
    if (!std::isfinite (single))
      reader.failAt (start + 4 * k, what + " entry " + std::to_string (k) + " is NaN or Inf");
    values.data ()[k] = static_cast<double> (single);
  }
}

inline void
appendName (std::string& out, const std::string& name, const std::string& what)
{
  if (name.empty () || name.size () > kMaxModelNameLength)
    throw InvalidInputError (what + " names need 1 to 255 bytes: '" + name + "'");
  for (char c : name)
    if (static_cast<unsigned char> (c) < 0x20 || c == 0x7f)
      throw InvalidInputError (what + " name '" + name + "' contains a control character");
  appendLittleEndian<std::uint16_t> (out, static_cast<std::uint16_t> (name.size ()));
  out += name;
}

/** A uint16-length name of 1..255 bytes without control characters. */
inline std::string
readName (ByteReader& reader, const std::string& what)
{
  const std::size_t at = reader.offset ();
  const std::uint16_t length = reader.read<std::uint16_t> (what + " length");
  if (length == 0 || length > kMaxModelNameLength)
    reader.failAt (at, what + " length " + std::to_string (length) + " outside [1, 255]");
  const std::string_view name = reader.readBytes (length, what);
  for (char c : name)
    if (static_cast<unsigned char> (c) < 0x20 || c == 0x7f)
      reader.failAt (at + 2, what + " contains a control character");
  return std::string (name);
}

inline std::uint32_t
unitCode (LengthUnit unit)
{
  switch (unit) {
  case LengthUnit::Millimetre: return 0;
  case LengthUnit::Centimetre: return 1;
  case LengthUnit::Metre: return 2;
  }
  return 0;
}

inline LengthUnit
readUnit (ByteReader& reader)
{
  const std::size_t at = reader.offset ();
  switch (reader.read<std::uint32_t> ("length unit")) {
  case 0: return LengthUnit::Millimetre;
  case 1: return LengthUnit::Centimetre;
  case 2: return LengthUnit::Metre;
  default: reader.failAt (at, "unknown length unit code");
  }
}

/** Metadata: uint32 count, then per entry a name (key) and a uint32-length value, keys strictly
  * increasing (std::map order), so that each table has one encoding. */
inline void
appendMetadata (std::string& out, const std::map<std::string, std::string>& metadata)
{
  appendLittleEndian<std::uint32_t> (out, static_cast<std::uint32_t> (metadata.size ()));
  for (const auto& [key, value] : metadata) {
    appendName (out, key, "metadata key");
    if (value.size () > std::numeric_limits<std::uint32_t>::max ())
      throw InvalidInputError ("metadata value of '" + key + "' is too long");
    appendLittleEndian<std::uint32_t> (out, static_cast<std::uint32_t> (value.size ()));
    out += value;
  }
}

inline std::map<std::string, std::string>
readMetadata (ByteReader& reader)
{
  const std::size_t at = reader.offset ();
  const std::uint32_t count = reader.read<std::uint32_t> ("metadata count");
  constexpr std::size_t kSmallestEntry = 2 + 1 + 4;
  if (count > reader.remaining () / kSmallestEntry)
    reader.failAt (at, "metadata count " + std::to_string (count) + " exceeds the payload");
  std::map<std::string, std::string> metadata;
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::size_t key_at = reader.offset ();
    std::string key = readName (reader, "metadata key");
    if (!metadata.empty () && !(metadata.rbegin ()->first < key))
      reader.failAt (key_at, "metadata key '" + key + "' is a duplicate or out of order");
    const std::size_t value_at = reader.offset ();
    const std::uint32_t length = reader.read<std::uint32_t> ("metadata value length");
    if (length > reader.remaining ())
      reader.failAt (value_at, "metadata value of '" + key + "' exceeds the payload");
    metadata.emplace_hint (metadata.end (), std::move (key), std::string (reader.readBytes (length, "metadata value")));
  }
  return metadata;
}

/** The face template blob embedded at the reader's position; offsets in errors refer to the whole file
  * (\a base is where the reader's bytes start in it). */
inline FaceTemplate
readEmbeddedTemplate (ByteReader& reader, std::string_view bytes, std::size_t base)
{
  std::size_t consumed = 0;
  const std::size_t at = reader.offset ();
  FaceTemplate face_template =
    parseFaceTemplate (bytes.substr (at), reader.source (), &consumed, base + at);
  reader.seek (at + consumed);
  return face_template;
}

/** Fails unless \a matrix has orthonormal columns to \a tolerance (float32 storage rounds them). */
inline void
requireOrthonormalColumns (const ByteReader& reader, std::size_t at, const Eigen::MatrixXd& matrix, double tolerance,
                           const std::string& what)
{
  const Eigen::MatrixXd gram = matrix.transpose () * matrix;
  if ((gram - Eigen::MatrixXd::Identity (gram.rows (), gram.cols ())).cwiseAbs ().maxCoeff () > tolerance)
    reader.failAt (at, what + " columns are not orthonormal");
}

} // namespace io_detail
} // namespace mlwave
} // namespace pcl
