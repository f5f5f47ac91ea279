#include "output_set.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/mesh_io.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <unistd.h>

using namespace pcl::mlwave;
namespace fs = std::filesystem;

namespace mlw_app {

namespace {

const char* kStagingTag = ".set.tmp";

fs::path
folderOf (const std::string& path)
{
  const fs::path parent = fs::path (path).parent_path ();
  return parent.empty () ? fs::path (".") : parent;
}

bool
startsWith (const std::string& text, const std::string& prefix)
{
  return text.compare (0, prefix.size (), prefix) == 0;
}

/** Whether the process of a staging folder named ...set.tmp<PID> is gone (another live run keeps its folder). */
bool
ownerGone (const std::string& name, const std::string& prefix)
{
  const std::string digits = name.substr (prefix.size ());
  if (digits.empty () || !std::all_of (digits.begin (), digits.end (), [] (unsigned char c) { return std::isdigit (c); }))
    return true;
  const long pid = std::strtol (digits.c_str (), nullptr, 10);
  return pid != ::getpid () && ::kill (static_cast<pid_t> (pid), 0) != 0 && errno == ESRCH;
}

} // namespace

void
checkOutputPath (const std::string& path)
{
  if (path.empty ())
    throw InvalidInputError ("an output path is empty");
  std::error_code error;
  if (fs::is_directory (path, error))
    throw InvalidInputError (path + ": is a folder; give a file name");
  fs::path folder = folderOf (path);
  while (!fs::exists (folder, error)) {
    if (!folder.has_parent_path () || folder.parent_path () == folder) {
      folder = ".";
      break;
    }
    folder = folder.parent_path ();
  }
  if (!fs::is_directory (folder, error))
    throw InvalidInputError (path + ": cannot be written: " + folder.string () + " is not a folder");
  if (::access (folder.c_str (), W_OK | X_OK) != 0)
    throw InvalidInputError (path + ": cannot be written: folder " + folder.string () + ": " + std::strerror (errno));
}

std::string
writableMeshExtensionList ()
{
  std::string list;
  for (const std::string& extension : writableMeshExtensions ())
    list += (list.empty () ? "" : ", ") + extension;
  return list + " (gzip-compressed with .gz, except .pcd)";
}

void
checkMeshOutputPath (const std::string& path)
{
  const std::vector<std::string> writable = writableMeshExtensions ();
  const std::string extension = formatExtension (path);
  if (std::find (writable.begin (), writable.end (), extension) == writable.end ())
    throw InvalidInputError (path + ": unknown mesh format '" + extension + "'; write one of " +
                             writableMeshExtensionList ());
  if (extension == ".pcd" && isGzipPath (path))
    throw InvalidInputError (path + ": PCD files are written uncompressed; leave out the .gz");
  checkOutputPath (path);
}

OutputSet::OutputSet (std::vector<std::string> files) : files_ (std::move (files))
{
  if (files_.empty ())
    throw InvalidInputError ("an output set without files");
  const fs::path folder = folderOf (files_.back ());
  for (const std::string& file : files_)
    if (folderOf (file) != folder)
      throw InvalidInputError (file + ": not in the folder of " + files_.back () + " (one output set, one folder)");
  std::error_code error;
  fs::create_directories (folder, error);
  if (error)
    throw FileError (folder.string (), "cannot create the output folder: " + error.message ());

  // What killed runs left: staging folders of this commit file, temporaries of any of these files.
  const std::string prefix = "." + fs::path (files_.back ()).filename ().string () + kStagingTag;
  std::vector<std::string> temporaries;
  for (const std::string& file : files_)
    temporaries.push_back ("." + fs::path (file).filename ().string () + ".tmp");
  for (fs::directory_iterator it (folder, error), end; !error && it != end; it.increment (error)) {
    const std::string name = it->path ().filename ().string ();
    std::error_code ignored;
    if (startsWith (name, prefix) && ownerGone (name, prefix))
      fs::remove_all (it->path (), ignored);
    else if (std::any_of (temporaries.begin (), temporaries.end (),
                          [&] (const std::string& t) { return startsWith (name, t); }))
      fs::remove (it->path (), ignored);
  }

  staging_ = (folder / (prefix + std::to_string (::getpid ()))).string ();
  fs::remove_all (staging_, error);
  if (!fs::create_directory (staging_, error) || error)
    throw FileError (staging_, "cannot create the staging folder: " + error.message ());
}

OutputSet::~OutputSet ()
{
  std::error_code ignored;
  fs::remove_all (staging_, ignored);
}

std::string
OutputSet::staged (std::size_t i) const
{
  return (fs::path (staging_) / fs::path (files_.at (i)).filename ()).string ();
}

void
OutputSet::commit (const std::function<void (const std::string&)>& moved)
{
  for (std::size_t i = 0; i < files_.size (); ++i)
    if (!fs::is_regular_file (staged (i)))
      throw FileError (files_[i], "was not written (output set incomplete)");
  std::error_code error;
  fs::remove (files_.back (), error);  // from here until the last move, no commit file: the set is unfinished
  if (error)
    throw FileError (files_.back (), "cannot replace: " + error.message ());
  for (std::size_t i = 0; i < files_.size (); ++i) {
    if (std::rename (staged (i).c_str (), files_[i].c_str ()) != 0)
      throw FileError (files_[i], std::string ("cannot replace: ") + std::strerror (errno));
    if (moved)
      moved (files_[i]);
  }
  fs::remove_all (staging_, error);
}

} // namespace mlw_app
