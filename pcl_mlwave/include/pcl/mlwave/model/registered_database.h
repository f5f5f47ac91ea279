#pragma once

#include <pcl/mlwave/template/grid_resampler.h>
#include <pcl/mlwave/common/progress.h>
#include <pcl/mlwave/model/training_database.h>

#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief One registered mesh of a training database, with its identity and expression labels. */
struct RegisteredShapeFile
{
  std::string path;
  std::string identity;
  std::string expression;
};

/** \brief The meshes of a BU-3DFE-layout folder: ROOT/F0001/F0001_HA03WH_F3D.wrl (identity "F0001", expression
  * "HA03"; any subject prefix, race code and mesh extension that loadMesh reads). Sorted by path. Throws
  * FileError when the folder is missing or holds no such file. */
std::vector<RegisteredShapeFile>
scanBu3dfeFolder (const std::string& root);

/** \brief A CSV manifest: a header line "mesh,identity,expression", then one row per mesh (paths relative to
  * the manifest's folder). Throws FileError naming the line for malformed rows. */
std::vector<RegisteredShapeFile>
loadShapeManifest (const std::string& path);

/** \brief Loads, checks and resamples registered meshes into the trainer's layout.
  *
  * Identities are sorted by name, expressions too with NE00 first. Every mesh must have at least the
  * resampler's template vertex count (its first vertices are the template's). A missing identity x expression
  * cell is an error naming it, unless \a impute: then it is filled additively (identity mean + expression mean -
  * overall mean, over the cells present), and \a report receives one line per imputed cell. Meshes are loaded on
  * \a threads threads (0: all cores); \a progress is told of each.
  */
TrainingDatabase
resampleRegisteredDatabase (const std::vector<RegisteredShapeFile>& files, const GridResampler& resampler, bool impute,
                            std::vector<std::string>* report = nullptr, const ProgressCallback& progress = {},
                            unsigned threads = 0);

} // namespace mlwave
} // namespace pcl
