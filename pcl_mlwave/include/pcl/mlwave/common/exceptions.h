#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace pcl {
namespace mlwave {

/** \brief Base of every exception that pcl_mlwave throws. */
class MlwException : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/** \brief A file could not be read or written, or its content is malformed.
  *
  * Every reader and writer reports problems with this one type. what() names the file and,
  * where there is one, the place: "scan.obj:12: face index 40 out of range [1, 30]" for text
  * formats, "scan.bnt@byte 1024: ..." for binary ones.
  */
class FileError : public MlwException
{
public:
  /** \brief Where in the file the problem is. */
  enum class Location { None, Line, ByteOffset };

  /** \brief A problem with the file as a whole (missing, unreadable, empty, ...). */
  FileError (const std::string& file, const std::string& message);

  /** \brief A problem on a 1-based line of a text file. */
  static FileError
  atLine (const std::string& file, std::size_t line, const std::string& message);

  /** \brief A problem at a 0-based byte offset of a binary file. */
  static FileError
  atByte (const std::string& file, std::size_t offset, const std::string& message);

  const std::string&
  getFile () const { return file_; }

  const std::string&
  getMessage () const { return message_; }

  Location
  getLocationKind () const { return location_kind_; }

  /** \brief The line (Location::Line) or byte offset (Location::ByteOffset); 0 otherwise. */
  std::size_t
  getLocation () const { return location_; }

private:
  FileError (const std::string& file, Location kind, std::size_t location, const std::string& message);

  std::string file_;
  std::string message_;
  Location location_kind_ = Location::None;
  std::size_t location_ = 0;
};

/** \brief A caller passed arguments that cannot be honoured (sizes that disagree, ...). */
class InvalidInputError : public MlwException
{
public:
  using MlwException::MlwException;
};

} // namespace mlwave
} // namespace pcl
