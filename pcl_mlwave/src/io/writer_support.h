#pragma once
// Pieces shared by the writers: the checks before formatting, and the one way files are saved.

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/common/mesh.h>

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {
namespace io_detail {

/** Mesh::validate, and what every reader refuses besides: NaN or Inf in the normals and (where the
  * format stores them, \a with_texcoords) texture coordinates. A writer calls this first so that it
  * never produces a file that its own reader rejects; InvalidInputError names \a what. */
inline void
validateForOutput (const Mesh& mesh, const std::string& what, bool with_texcoords)
{
  mesh.validate (what);
  if (!mesh.normals.allFinite ())
    throw InvalidInputError (what + ": normals contain NaN or Inf");
  if (with_texcoords && !mesh.texcoords.allFinite ())
    throw InvalidInputError (what + ": texture coordinates contain NaN or Inf");
}

/** Writes \a bytes to \a path atomically, gzip-compressed when \a path ends in ".gz" (every
  * saveXxx does this, and every loadXxx reads such files back). */
inline void
saveOutput (const std::string& path, std::string_view bytes)
{
  if (isGzipPath (path))
    writeFileAtomically (path, gzipCompress (bytes));
  else
    writeFileAtomically (path, bytes);
}

} // namespace io_detail
} // namespace mlwave
} // namespace pcl
