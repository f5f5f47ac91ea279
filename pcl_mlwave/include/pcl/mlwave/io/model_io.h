#pragma once

#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Version of the multilinear wavelet model file written by formatModel. */
inline constexpr std::uint32_t kModelFormatVersion = 1;

/** \brief The model as a versioned little-endian binary file (".mlw"; ".mlw.gz" is read too).
  *
  * Envelope: magic "MLWMODEL", uint32 version, uint32 flags (0), uint64 payload size, payload, CRC-32 of all
  * before it. Payload:
  * - uint32 wavelet basis (0 linear, 1 cubic), uint32 cubic update rings;
  * - the grid hierarchy: uint32 base rows, base cols, levels (the hierarchy is rebuilt from it at load);
  * - uint32 identity rank m2, expression rank m3, training identities, training expressions, coefficients n;
  * - uint32 unit (0 mm, 1 cm, 2 m);
  * - uint32 metadata entries, each uint16 key length + key, uint32 value length + value;
  * - the face template, as the nested blob of formatFaceTemplate;
  * - float32 arrays, coefficient-major: means (3 n), cores (3 m2 m3 n), identity weight means (m2 n),
  *   expression weight means (m3 n), identity spreads (m2 n), expression spreads (m3 n).
  * Floats are float32 in the file (the solver works in double). The synthesis basis is not stored: it is
  * rebuilt at load (about 50 ms for the linear basis, 1 s for the cubic one), cheaper than reading its
  * 2-17 million entries.
  */
std::string
formatModel (const MultilinearWaveletModel& model);

/** \brief Parses a model file; throws FileError with the byte offset for a foreign or truncated file, a
  * checksum mismatch, or content that does not fit together. */
MultilinearWaveletModel
parseModel (std::string_view bytes, const std::string& source);

MultilinearWaveletModel
loadModel (const std::string& path);

/** \brief Writes formatModel (model) atomically (gzip-compressed when \a path ends in ".gz"). */
void
saveModel (const std::string& path, const MultilinearWaveletModel& model);

} // namespace mlwave
} // namespace pcl
