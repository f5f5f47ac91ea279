#pragma once
// The envelope shared by pcl_mlwave's own binary files (face template, models): an 8-byte magic,
// uint32 version, uint32 flags (0), uint64 payload size, the payload, and a CRC-32 of everything before it.
// All little-endian. Envelopes nest: a model embeds its face template's envelope verbatim.

#include <pcl/mlwave/common/exceptions.h>

#include "io/byte_reader.h"

#include <zlib.h>

#include <cstring>
#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {
namespace io_detail {

constexpr std::size_t kEnvelopeHeaderSize = 24;
constexpr std::size_t kEnvelopeTrailerSize = 4;

inline std::uint32_t
crc32Of (std::string_view bytes)
{
  uLong crc = crc32 (0L, Z_NULL, 0);
  std::size_t done = 0;
  while (done < bytes.size ()) {  // zlib takes uInt lengths
    const std::size_t piece = std::min<std::size_t> (bytes.size () - done, 1u << 30);
    crc = crc32 (crc, reinterpret_cast<const Bytef*> (bytes.data () + done), static_cast<uInt> (piece));
    done += piece;
  }
  return static_cast<std::uint32_t> (crc);
}

/** Wraps \a payload: magic (exactly 8 bytes), version, flags 0, size, payload, CRC. */
inline std::string
wrapEnvelope (const char (&magic)[9], std::uint32_t version, std::string_view payload)
{
  std::string out (magic, 8);
  appendLittleEndian<std::uint32_t> (out, version);
  appendLittleEndian<std::uint32_t> (out, 0);
  appendLittleEndian<std::uint64_t> (out, payload.size ());
  out.append (payload.data (), payload.size ());
  appendLittleEndian<std::uint32_t> (out, crc32Of (out));
  return out;
}

/** Checks an envelope at the start of \a bytes and returns its payload; \a what names the kind of file.
  * With \a consumed, trailing bytes are allowed (nested envelopes) and the envelope's size is returned;
  * without, the envelope must span all of \a bytes. */
inline std::string_view
unwrapEnvelope (std::string_view bytes, const char (&magic)[9], std::uint32_t version, const std::string& source,
                const std::string& what, std::size_t* consumed = nullptr)
{
  if (bytes.empty ())
    throw FileError::atByte (source, 0, "empty file, not a " + what);
  if (bytes.size () < 8 || std::memcmp (bytes.data (), magic, 8) != 0)
    throw FileError::atByte (source, 0, "not a " + what + " (bad magic)");
  ByteReader header (bytes, source);
  header.seek (8);
  const std::uint32_t stored_version = header.read<std::uint32_t> ("format version");
  if (stored_version != version)
    header.failAt (8, "unsupported " + what + " version " + std::to_string (stored_version) + " (this build reads " +
                        std::to_string (version) + ")");
  const std::uint32_t flags = header.read<std::uint32_t> ("flags");
  if (flags != 0)
    header.failAt (12, "unknown flags " + std::to_string (flags));
  const std::uint64_t payload_size = header.read<std::uint64_t> ("payload size");
  const std::size_t available = bytes.size () - kEnvelopeHeaderSize;
  if (available < kEnvelopeTrailerSize || payload_size > available - kEnvelopeTrailerSize)
    header.failAt (16, "truncated: the header announces " + std::to_string (payload_size) + " payload bytes, " +
                         std::to_string (available < kEnvelopeTrailerSize ? 0 : available - kEnvelopeTrailerSize) +
                         " present");
  const std::size_t body_size = kEnvelopeHeaderSize + static_cast<std::size_t> (payload_size);
  const std::size_t total = body_size + kEnvelopeTrailerSize;
  if (!consumed && bytes.size () != total)
    throw FileError::atByte (source, total, std::to_string (bytes.size () - total) + " unexpected bytes after the " + what);
  ByteReader trailer (bytes.substr (0, total), source);
  trailer.seek (body_size);
  if (trailer.read<std::uint32_t> ("checksum") != crc32Of (bytes.substr (0, body_size)))
    throw FileError::atByte (source, body_size, "checksum mismatch: the " + what + " is corrupt");
  if (consumed)
    *consumed = total;
  return bytes.substr (kEnvelopeHeaderSize, static_cast<std::size_t> (payload_size));
}

} // namespace io_detail
} // namespace mlwave
} // namespace pcl
