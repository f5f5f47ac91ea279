#include <pcl/mlwave/common/exceptions.h>

namespace pcl {
namespace mlwave {

namespace {
std::string
describe (const std::string& file, FileError::Location kind, std::size_t location, const std::string& message)
{
  switch (kind) {
    case FileError::Location::Line:
      return file + ":" + std::to_string (location) + ": " + message;
    case FileError::Location::ByteOffset:
      return file + "@byte " + std::to_string (location) + ": " + message;
    case FileError::Location::None:
      break;
  }
  return file + ": " + message;
}
} // namespace

FileError::FileError (const std::string& file, const std::string& message)
: FileError (file, Location::None, 0, message)
{}

FileError::FileError (const std::string& file, Location kind, std::size_t location, const std::string& message)
: MlwException (describe (file, kind, location, message))
, file_ (file)
, message_ (message)
, location_kind_ (kind)
, location_ (location)
{}

FileError
FileError::atLine (const std::string& file, std::size_t line, const std::string& message)
{
  return FileError (file, Location::Line, line, message);
}

FileError
FileError::atByte (const std::string& file, std::size_t offset, const std::string& message)
{
  return FileError (file, Location::ByteOffset, offset, message);
}

} // namespace mlwave
} // namespace pcl
