#pragma once

#include <pcl/mlwave/model/local_wavelet_pca.h>

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief Version of the local wavelet PCA format written by formatLocalWaveletPca. */
inline constexpr std::uint32_t kLocalWaveletPcaFormatVersion = 1;

/** \brief Everything a local wavelet PCA file holds, before the hierarchy is built from its description. */
struct LocalWaveletPcaContent
{
  FaceTemplate face_template;
  /** The grid hierarchy: a base_rows x base_cols grid refined levels times (SubdivisionHierarchyFactory::regularGrid). */
  int base_rows = 0;
  int base_cols = 0;
  int levels = 0;
  WaveletBasis basis = WaveletBasis::Linear;
  int cubic_update_rings = LiftingWavelet::kDefaultCubicUpdateRings;
  int num_identities = 0;
  std::vector<std::string> expression_labels;
  std::vector<CoefficientPca> expressions;
  LengthUnit unit = LengthUnit::Millimetre;
  std::map<std::string, std::string> metadata;
};

/** \brief The local wavelet PCA as a little-endian binary file (".mlwl").
  *
  * Envelope (as the face template's): magic "MLWLOPCA", uint32 version, uint32 flags (0), uint64 payload
  * size, the payload, CRC-32 of everything before it. Payload:
  * - the face template blob (formatFaceTemplate), embedded as it is;
  * - the hierarchy as its grid description: uint32 base rows, base cols, levels; the finest grid must be
  *   the template's;
  * - uint32 wavelet basis (0 linear, 1 cubic), uint32 cubic update rings (0..4);
  * - uint32 training identities, uint32 expressions E, uint32 length unit (0 mm, 1 cm, 2 m);
  * - E labels (uint16 length, 1..255 bytes, no control characters, unique);
  * - per expression, float32: means (3 x n), components (9 x n, orthonormal 3 x 3 per coefficient) and
  *   spreads (3 x n, non-negative), column-major, n = template vertices, coefficient (hierarchy) order;
  * - metadata: uint32 count, then per entry uint16 key length, key, uint32 value length, value (keys
  *   strictly increasing).
  * Values are stored as float32; formatting a loaded model gives the same bytes again.
  */
std::string
formatLocalWaveletPcaContent (const LocalWaveletPcaContent& content);

/** \brief Parses and validates the bytes of a local wavelet PCA file without building the hierarchy
  * (standard library and Eigen only: this is what the fuzzer runs). Throws FileError with the byte offset
  * for a foreign magic, another version, truncation, a checksum mismatch and any inconsistent content. */
LocalWaveletPcaContent
parseLocalWaveletPcaContent (std::string_view bytes, const std::string& source);

/** \brief The content of \a model (its hierarchy as a grid description). */
LocalWaveletPcaContent
describeLocalWaveletPca (const LocalWaveletPca& model);

/** \brief Builds the model of \a content (the hierarchy from its grid description); throws
  * InvalidInputError for content that does not make a model. */
LocalWaveletPca
assembleLocalWaveletPca (LocalWaveletPcaContent content);

/** \brief formatLocalWaveletPcaContent (describeLocalWaveletPca (model)); throws InvalidInputError for a
  * value float32 cannot hold. */
std::string
formatLocalWaveletPca (const LocalWaveletPca& model);

/** \brief Parses a local wavelet PCA file and builds the model; errors as parseLocalWaveletPcaContent. */
LocalWaveletPca
parseLocalWaveletPca (std::string_view bytes, const std::string& source);

/** \brief Reads a local wavelet PCA file (gzip-compressed files are accepted). */
LocalWaveletPca
loadLocalWaveletPca (const std::string& path);

/** \brief Writes formatLocalWaveletPca (model) atomically; gzip-compressed when \a path ends in ".gz". */
void
saveLocalWaveletPca (const std::string& path, const LocalWaveletPca& model);

} // namespace mlwave
} // namespace pcl
