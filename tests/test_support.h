#pragma once
// Shared helpers for the GoogleTest suite: scratch directories and error assertions.

#include <pcl/mlwave/common/exceptions.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace pcl {
namespace mlwave {
namespace test {

/** \brief A fresh directory under the system temp dir, removed with everything in it. */
class ScratchDir
{
public:
  ScratchDir ()
  {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path () /
            ("mlw_test_" + std::to_string (device ()) + "_" + std::to_string (device ()));
    std::filesystem::create_directories (path_);
  }
  ~ScratchDir () { std::error_code ignored; std::filesystem::remove_all (path_, ignored); }
  ScratchDir (const ScratchDir&) = delete;
  ScratchDir& operator= (const ScratchDir&) = delete;

  std::string file (const std::string& name) const { return (path_ / name).string (); }
  const std::filesystem::path& path () const { return path_; }

  /** \brief Writes \a bytes verbatim to \a name and returns its full path. */
  std::string
  write (const std::string& name, const std::string& bytes) const
  {
    const std::string full = file (name);
    std::ofstream out (full, std::ios::binary);
    out.write (bytes.data (), static_cast<std::streamsize> (bytes.size ()));
    return full;
  }

private:
  std::filesystem::path path_;
};

inline std::string
readAll (const std::string& path)
{
  std::ifstream in (path, std::ios::binary);
  return std::string (std::istreambuf_iterator<char> (in), std::istreambuf_iterator<char> ());
}

inline std::string
ictPath (const std::string& name)
{
  return std::string (MLW_ICT_DIR) + "/FaceXModel/" + name;
}

inline bool
haveIct ()
{
  return std::filesystem::exists (ictPath ("generic_neutral_mesh.obj.gz"));
}

} // namespace test
} // namespace mlwave
} // namespace pcl

/** Asserts that \a statement throws FileError whose what() contains \a substring, and whose
  * location kind is \a kind (pcl::mlwave::FileError::Location::Line, ...). */
#define MLW_EXPECT_FILE_ERROR(statement, substring, kind)                                         \
  do {                                                                                            \
    try {                                                                                         \
      statement;                                                                                  \
      ADD_FAILURE () << "expected FileError containing '" << (substring) << "'";                  \
    }                                                                                             \
    catch (const pcl::mlwave::FileError& error) {                                                 \
      EXPECT_NE (std::string (error.what ()).find (substring), std::string::npos) << error.what (); \
      EXPECT_EQ (error.getLocationKind (), (kind)) << error.what ();                               \
    }                                                                                             \
  } while (0)
