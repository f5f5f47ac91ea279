#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

#include <fcntl.h>
#include <unistd.h>

namespace pcl {
namespace mlwave {

namespace {
// zlib counts bytes in uInt; buffers are handed to it in pieces no larger than this.
constexpr std::size_t kZlibPieceBytes = std::size_t (1) << 30;

std::string
lowerCase (std::string text)
{
  std::transform (text.begin (), text.end (), text.begin (),
                  [] (unsigned char c) { return static_cast<char> (std::tolower (c)); });
  return text;
}

bool
endsWith (const std::string& text, const std::string& suffix)
{
  return text.size () >= suffix.size () && text.compare (text.size () - suffix.size (), suffix.size (), suffix) == 0;
}
} // namespace

std::string
gunzipIfCompressed (std::string bytes, const std::string& source, std::size_t max_bytes)
{
  if (bytes.size () < 2 || static_cast<unsigned char> (bytes[0]) != 0x1f || static_cast<unsigned char> (bytes[1]) != 0x8b)
    return bytes;
  z_stream stream {};
  if (inflateInit2 (&stream, 15 + 32) != Z_OK)
    throw FileError (source, "cannot initialise gzip decompression");
  // zlib's counters are uInt-sized and restart with every gzip member, so the offsets into both
  // buffers are kept here and handed to zlib in pieces.
  std::size_t consumed = 0, produced = 0;
  const auto fail = [&] (const std::string& message) {
    inflateEnd (&stream);
    throw FileError::atByte (source, consumed, message);
  };
  std::string output (std::min (std::max<std::size_t> (bytes.size () * 4, 1 << 16), std::max<std::size_t> (max_bytes, 1)),
                      '\0');
  while (true) {
    if (produced == output.size ()) {
      if (output.size () >= max_bytes)
        fail ("gzip content larger than " + std::to_string (max_bytes) + " bytes");
      output.resize (std::min (output.size () * 2, max_bytes));
    }
    const std::size_t in_piece = std::min (bytes.size () - consumed, kZlibPieceBytes);
    const std::size_t out_piece = std::min (output.size () - produced, kZlibPieceBytes);
    stream.next_in = reinterpret_cast<Bytef*> (&bytes[consumed]);
    stream.avail_in = static_cast<uInt> (in_piece);
    stream.next_out = reinterpret_cast<Bytef*> (&output[produced]);
    stream.avail_out = static_cast<uInt> (out_piece);
    const int status = inflate (&stream, Z_NO_FLUSH);
    consumed += in_piece - stream.avail_in;
    produced += out_piece - stream.avail_out;
    if (status == Z_STREAM_END) {
      if (consumed == bytes.size ())
        break;
      // Concatenated gzip members are legal; anything else after a member is not.
      if (bytes.size () - consumed < 2 || static_cast<unsigned char> (bytes[consumed]) != 0x1f ||
          static_cast<unsigned char> (bytes[consumed + 1]) != 0x8b)
        fail (std::to_string (bytes.size () - consumed) + " bytes of unexpected data after the gzip stream");
      if (inflateReset (&stream) != Z_OK)
        fail ("cannot restart gzip decompression");
      continue;
    }
    if (status != Z_OK)
      fail (status == Z_BUF_ERROR ? "truncated gzip stream" : "corrupt gzip stream");
  }
  output.resize (produced);
  inflateEnd (&stream);
  return output;
}

std::string
readFileBytes (const std::string& path)
{
  std::error_code error;
  if (std::filesystem::is_directory (path, error))
    throw FileError (path, "is a directory, not a file");
  std::FILE* file = std::fopen (path.c_str (), "rb");
  if (!file)
    throw FileError (path, std::string ("cannot open: ") + std::strerror (errno));
  std::string bytes;
  char buffer[1 << 16];
  std::size_t got;
  while ((got = std::fread (buffer, 1, sizeof (buffer), file)) > 0)
    bytes.append (buffer, got);
  const bool failed = std::ferror (file);
  std::fclose (file);
  if (failed)
    throw FileError (path, "read error");
  return gunzipIfCompressed (std::move (bytes), path);
}

void
writeFileAtomically (const std::string& path, std::string_view bytes)
{
  const std::filesystem::path target (path);
  std::filesystem::path directory = target.parent_path ();
  if (directory.empty ())
    directory = ".";
  std::random_device device;
  const std::filesystem::path temporary =
    directory / ("." + target.filename ().string () + ".tmp" + std::to_string (device ()));
  const int fd = ::open (temporary.c_str (), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0)
    throw FileError (path, std::string ("cannot create: ") + std::strerror (errno));
  std::size_t written = 0;
  while (written < bytes.size ()) {
    const ssize_t n = ::write (fd, bytes.data () + written, bytes.size () - written);
    if (n < 0) {
      if (errno == EINTR)
        continue;
      const std::string reason = std::strerror (errno);
      ::close (fd);
      ::unlink (temporary.c_str ());
      throw FileError (path, "write failed: " + reason);
    }
    written += static_cast<std::size_t> (n);
  }
  if (::fsync (fd) != 0 || ::close (fd) != 0) {
    const std::string reason = std::strerror (errno);
    ::unlink (temporary.c_str ());
    throw FileError (path, "write failed: " + reason);
  }
  if (std::rename (temporary.c_str (), path.c_str ()) != 0) {
    const std::string reason = std::strerror (errno);
    ::unlink (temporary.c_str ());
    throw FileError (path, "cannot replace: " + reason);
  }
}

std::string
gzipCompress (std::string_view bytes)
{
  z_stream stream {};
  if (deflateInit2 (&stream, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw MlwException ("cannot initialise gzip compression");
  std::string output;
  output.reserve (deflateBound (&stream, static_cast<uLong> (std::min (bytes.size (), kZlibPieceBytes))) + 32);
  // zlib takes uInt-sized pieces; larger inputs are fed in several.
  std::size_t consumed = 0;
  char buffer[1 << 16];
  int status = Z_OK;
  while (status != Z_STREAM_END) {
    const std::size_t piece = std::min (bytes.size () - consumed, kZlibPieceBytes);
    const bool last = consumed + piece == bytes.size ();
    stream.next_in = reinterpret_cast<Bytef*> (const_cast<char*> (bytes.data () + consumed));
    stream.avail_in = static_cast<uInt> (piece);
    do {
      stream.next_out = reinterpret_cast<Bytef*> (buffer);
      stream.avail_out = sizeof (buffer);
      status = deflate (&stream, last ? Z_FINISH : Z_NO_FLUSH);
      if (status == Z_STREAM_ERROR) {
        deflateEnd (&stream);
        throw MlwException ("gzip compression failed");
      }
      output.append (buffer, sizeof (buffer) - stream.avail_out);
    } while (stream.avail_out == 0);
    consumed += piece - stream.avail_in;
  }
  deflateEnd (&stream);
  return output;
}

std::string
formatExtension (const std::string& path)
{
  std::string name = lowerCase (std::filesystem::path (path).filename ().string ());
  if (endsWith (name, ".gz"))
    name.resize (name.size () - 3);
  const std::size_t dot = name.rfind ('.');
  return dot == std::string::npos ? std::string () : name.substr (dot);
}

bool
isGzipPath (const std::string& path)
{
  return endsWith (lowerCase (path), ".gz");
}

} // namespace mlwave
} // namespace pcl
