#pragma once
// Output files checked before the work that makes them, and written as one set: a tool that writes a mesh and
// its sidecars must never leave the sidecars of one run beside the mesh of another.

#include <functional>
#include <string>
#include <vector>

namespace mlw_app {

/** Throws InvalidInputError naming \a path unless it can be written: not a folder, and its folder (or the
  * nearest folder above it that exists, for a path whose folders are still to be made) a writable folder. */
void
checkOutputPath (const std::string& path);

/** checkOutputPath, and the extension is one saveMesh writes (listed in the error otherwise). */
void
checkMeshOutputPath (const std::string& path);

/** The writable mesh extensions for --help: ".obj, .ply, .off, .wrl, .stl, .pcd (also .gz)". */
std::string
writableMeshExtensionList ();

/** \brief A set of output files in one folder, written into a hidden staging folder beside them and then moved
  * into place with the last file (the commit file, a tool's main output) last.
  *
  * The commit file's old version is removed before anything else is moved, so a run killed at any moment
  * leaves either the whole old set or the whole new one with a commit file, never a commit file beside another
  * run's sidecars (sidecars without a commit file are an unfinished set). Staging folders and writeFileAtomically
  * temporaries of these files left by a killed run are removed when the next set for the same files starts. */
class OutputSet
{
public:
  /** \a files: the final paths, all in one folder, the commit file last. Creates the folder and the staging
    * folder (FileError when it cannot). */
  explicit OutputSet (std::vector<std::string> files);
  /** Removes the staging folder and whatever it holds when the set was not committed (an error before commit). */
  ~OutputSet ();
  OutputSet (const OutputSet&) = delete;
  OutputSet& operator= (const OutputSet&) = delete;

  /** Where to write file \a i now (the same name, inside the staging folder). */
  std::string staged (std::size_t i) const;

  /** Moves every staged file into place, the commit file last; \a moved (for tests) is called after each move
    * with the final path. Throws FileError when a staged file is missing or a move fails. */
  void commit (const std::function<void (const std::string&)>& moved = {});

private:
  std::vector<std::string> files_;
  std::string staging_;
};

} // namespace mlw_app
