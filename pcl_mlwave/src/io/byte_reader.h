#pragma once
// Bounds-checked reading of binary formats, with the byte offset kept for errors.

#include <pcl/mlwave/common/exceptions.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace pcl {
namespace mlwave {
namespace io_detail {

enum class Endian { Little, Big };

template <typename T> T
byteSwapped (T value)
{
  static_assert (std::is_trivially_copyable<T>::value, "byteSwapped needs a plain value");
  unsigned char bytes[sizeof (T)];
  std::memcpy (bytes, &value, sizeof (T));
  for (std::size_t i = 0; i < sizeof (T) / 2; ++i)
    std::swap (bytes[i], bytes[sizeof (T) - 1 - i]);
  std::memcpy (&value, bytes, sizeof (T));
  return value;
}

inline constexpr bool kHostIsLittleEndian =
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  false;
#else
  true;
#endif

class ByteReader
{
public:
  ByteReader (std::string_view bytes, std::string source) : bytes_ (bytes), source_ (std::move (source)) {}

  std::size_t offset () const { return offset_; }
  std::size_t remaining () const { return bytes_.size () - offset_; }
  std::size_t size () const { return bytes_.size (); }
  const std::string& source () const { return source_; }

  /** Fails unless \a count more bytes are there: checked before every allocation from a header. */
  void
  require (std::size_t count, const std::string& what) const
  {
    if (count > remaining ())
      fail ("truncated: " + what + " needs " + std::to_string (count) + " bytes, " + std::to_string (remaining ()) +
            " left");
  }

  template <typename T> T
  read (const std::string& what, Endian endian = Endian::Little)
  {
    require (sizeof (T), what);
    T value;
    std::memcpy (&value, bytes_.data () + offset_, sizeof (T));
    offset_ += sizeof (T);
    if ((endian == Endian::Little) != kHostIsLittleEndian)
      value = byteSwapped (value);
    return value;
  }

  std::string_view
  readBytes (std::size_t count, const std::string& what)
  {
    require (count, what);
    const std::string_view view = bytes_.substr (offset_, count);
    offset_ += count;
    return view;
  }

  void seek (std::size_t offset) { offset_ = offset > bytes_.size () ? bytes_.size () : offset; }

  [[noreturn]] void fail (const std::string& message) const { failAt (offset_, message); }

  [[noreturn]] void
  failAt (std::size_t offset, const std::string& message) const
  {
    throw FileError::atByte (source_, offset, message);
  }

private:
  std::string_view bytes_;
  std::string source_;
  std::size_t offset_ = 0;
};

/** Appends \a value to \a out in little-endian byte order. */
template <typename T> void
appendLittleEndian (std::string& out, T value)
{
  if (!kHostIsLittleEndian)
    value = byteSwapped (value);
  char bytes[sizeof (T)];
  std::memcpy (bytes, &value, sizeof (T));
  out.append (bytes, sizeof (T));
}

} // namespace io_detail
} // namespace mlwave
} // namespace pcl
