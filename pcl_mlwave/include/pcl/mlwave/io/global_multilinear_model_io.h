#pragma once

#include <pcl/mlwave/model/global_multilinear_model.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Version of the global multilinear model format written by formatGlobalMultilinearModel. */
inline constexpr std::uint32_t kGlobalMultilinearModelFormatVersion = 1;

/** \brief The global multilinear model as a little-endian binary file (".mlwg").
  *
  * Envelope (as the face template's): magic "MLWGLOBL", uint32 version, uint32 flags (0), uint64 payload
  * size, the payload, CRC-32 of everything before it. Payload:
  * - the face template blob (formatFaceTemplate), embedded as it is;
  * - uint32 identities I, expressions E, identity rank m2, expression rank m3; uint32 length unit
  *   (0 mm, 1 cm, 2 m);
  * - float32 arrays, column-major: mean (3 V, vertex-interleaved), core (3 V x m2 m3, column j2 m3 + j3),
  *   U2 (I x m2), U3 (E x m3), identity weight mean and spread (m2 each), expression weight mean and spread
  *   (m3 each), identity spectrum (I), expression spectrum (E);
  * - metadata: uint32 count, then per entry uint16 key length, key, uint32 value length, value (keys
  *   strictly increasing).
  * Values are stored as float32, so a round trip is exact to float32 precision: formatting a loaded model
  * gives the same bytes again.
  */
std::string
formatGlobalMultilinearModel (const GlobalMultilinearModel& model);

/** \brief Parses a file made by formatGlobalMultilinearModel. Throws FileError with the byte offset for a
  * foreign magic, another version, truncation, a checksum mismatch and any inconsistent content (counts
  * against the template and the bytes left, NaN or Inf, ranks, non-orthonormal bases, negative spreads,
  * spectra that are not non-increasing, metadata order). */
GlobalMultilinearModel
parseGlobalMultilinearModel (std::string_view bytes, const std::string& source);

/** \brief Reads a global model file (gzip-compressed files are accepted). */
GlobalMultilinearModel
loadGlobalMultilinearModel (const std::string& path);

/** \brief Writes formatGlobalMultilinearModel (model) atomically; gzip-compressed when \a path ends in ".gz".
  * Throws InvalidInputError for a value float32 cannot hold. */
void
saveGlobalMultilinearModel (const std::string& path, const GlobalMultilinearModel& model);

} // namespace mlwave
} // namespace pcl
