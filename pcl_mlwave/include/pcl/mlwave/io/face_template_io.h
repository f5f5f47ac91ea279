#pragma once

#include <pcl/mlwave/template/face_template.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Version of the face template binary format written by formatFaceTemplate. */
inline constexpr std::uint32_t kFaceTemplateFormatVersion = 1;

/** \brief The face template as a self-delimiting little-endian binary blob (".mlwt").
  *
  * Layout: magic "MLWFTMPL" (8 bytes), uint32 version, uint32 flags (0), uint64 payload size, the payload,
  * and a CRC-32 (zlib) of everything before it. Payload: uint32 rows, uint32 cols; rows * cols x 3 float64
  * neutral coordinates (x, y, z per vertex, row-major vertex order); the mask as packed bits (LSB first,
  * padding bits zero); uint32 landmark count, then per landmark a uint16 name length, the name, uint32
  * weight count and (uint32 vertex, float64 weight) pairs; uint32 region count, then per region a uint16
  * name length, the name and its membership as packed bits. The same template always gives the same bytes,
  * so a model file can embed the blob as it is.
  */
std::string
formatFaceTemplate (const FaceTemplate& face_template);

/** \brief Parses a blob made by formatFaceTemplate.
  *
  * \param[in] bytes the blob; with \a consumed null it must be exactly one blob, otherwise it may be
  *   followed by other data and *consumed receives the blob's size.
  * \param[in] source names the data in errors.
  * \param[in] base_offset added to byte offsets in errors (the blob's place inside a larger file).
  * Throws FileError (with the byte offset) for a foreign magic, an unsupported version, truncation,
  * a checksum mismatch, and any inconsistent content.
  */
FaceTemplate
parseFaceTemplate (std::string_view bytes, const std::string& source, std::size_t* consumed = nullptr,
                   std::size_t base_offset = 0);

/** \brief Reads a face template file (gzip-compressed files are accepted). */
FaceTemplate
loadFaceTemplate (const std::string& path);

/** \brief Writes formatFaceTemplate (face_template) atomically; gzip-compressed when \a path ends in ".gz". */
void
saveFaceTemplate (const std::string& path, const FaceTemplate& face_template);

} // namespace mlwave
} // namespace pcl
