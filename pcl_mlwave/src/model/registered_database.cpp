#include "../parallel_for.h"
#include "../progress_reporter.h"
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/csv.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/model/registered_database.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>

namespace pcl {
namespace mlwave {

std::vector<RegisteredShapeFile>
scanBu3dfeFolder (const std::string& root)
{
  if (!std::filesystem::is_directory (root))
    throw FileError (root, "not a folder");
  // F0001_HA03WH_F3D.wrl: subject, expression code + level, race code, "F3D".
  const std::regex name ("([A-Za-z]+[0-9]+)_([A-Z]{2}[0-9]{2})[A-Za-z]*_F3D(\\..+)");
  std::vector<RegisteredShapeFile> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator (root)) {
    if (!entry.is_regular_file ())
      continue;
    std::smatch match;
    const std::string filename = entry.path ().filename ().string ();
    if (!std::regex_match (filename, match, name))
      continue;
    const std::vector<std::string> readable = readableMeshExtensions ();
    if (std::find (readable.begin (), readable.end (), formatExtension (filename)) == readable.end ())
      continue;
    files.push_back ({entry.path ().string (), match[1], match[2]});
  }
  if (files.empty ())
    throw FileError (root, "no BU-3DFE-style meshes (SUBJECT/SUBJECT_XX00..._F3D.wrl) found");
  std::sort (files.begin (), files.end (), [] (const auto& a, const auto& b) { return a.path < b.path; });
  return files;
}

std::vector<RegisteredShapeFile>
loadShapeManifest (const std::string& path)
{
  const std::string text = readFileBytes (path);
  std::istringstream stream (text);
  std::string line;
  std::size_t number = 0;
  std::vector<RegisteredShapeFile> files;
  const std::filesystem::path folder = std::filesystem::path (path).parent_path ();
  while (std::getline (stream, line)) {
    ++number;
    if (!line.empty () && line.back () == '\r')
      line.pop_back ();
    if (line.empty () || line[0] == '#')
      continue;
    const std::vector<std::string> fields = splitCsvRow (line, path, number);
    if (number == 1 || (files.empty () && fields.size () == 3 && fields[0] == "mesh")) {
      if (fields != std::vector<std::string> {"mesh", "identity", "expression"})
        throw FileError::atLine (path, number, "the header must be 'mesh,identity,expression'");
      continue;
    }
    if (fields.size () != 3 || fields[0].empty () || fields[1].empty () || fields[2].empty ())
      throw FileError::atLine (path, number, "expected 'mesh,identity,expression', got '" + line.substr (0, 80) + "'");
    const std::filesystem::path mesh (fields[0]);
    files.push_back ({(mesh.is_absolute () ? mesh : folder / mesh).string (), fields[1], fields[2]});
  }
  if (files.empty ())
    throw FileError (path, "the manifest lists no meshes");
  return files;
}

TrainingDatabase
resampleRegisteredDatabase (const std::vector<RegisteredShapeFile>& files, const GridResampler& resampler, bool impute,
                            std::vector<std::string>* report, const ProgressCallback& progress, unsigned threads)
{
  std::vector<std::string> identities, expressions;
  for (const RegisteredShapeFile& file : files) {
    identities.push_back (file.identity);
    expressions.push_back (file.expression);
  }
  std::sort (identities.begin (), identities.end ());
  identities.erase (std::unique (identities.begin (), identities.end ()), identities.end ());
  std::sort (expressions.begin (), expressions.end (), [] (const std::string& a, const std::string& b) {
    return (a == "NE00") != (b == "NE00") ? a == "NE00" : a < b;
  });
  expressions.erase (std::unique (expressions.begin (), expressions.end ()), expressions.end ());
  const int ni = static_cast<int> (identities.size ()), ne = static_cast<int> (expressions.size ());
  if (ni < 2)
    throw InvalidInputError ("a training database needs at least 2 identities, found " + std::to_string (ni));
  const auto indexOf = [] (const std::vector<std::string>& names, const std::string& name) {
    return static_cast<int> (std::lower_bound (names.begin (), names.end (), name) - names.begin ());
  };
  std::map<std::pair<int, int>, const RegisteredShapeFile*> cells;
  for (const RegisteredShapeFile& file : files) {
    const int i = indexOf (identities, file.identity);
    const int e = static_cast<int> (std::find (expressions.begin (), expressions.end (), file.expression) - expressions.begin ());
    if (!cells.emplace (std::make_pair (i, e), &file).second)
      throw FileError (file.path, "a second mesh for identity " + file.identity + ", expression " + file.expression);
  }
  std::vector<std::pair<int, int>> missing;
  for (int i = 0; i < ni; ++i)
    for (int e = 0; e < ne; ++e)
      if (!cells.count ({i, e}))
        missing.emplace_back (i, e);
  if (!missing.empty () && !impute) {
    std::string list;
    for (std::size_t k = 0; k < std::min<std::size_t> (missing.size (), 5); ++k)
      list += (k ? ", " : "") + identities[static_cast<std::size_t> (missing[k].first)] + "/" +
              expressions[static_cast<std::size_t> (missing[k].second)];
    throw InvalidInputError (std::to_string (missing.size ()) + " identity x expression cells have no mesh (" + list +
                             (missing.size () > 5 ? ", ..." : "") + "); pass --impute to fill them");
  }

  TrainingDatabase database;
  database.identities = ni;
  database.expressions = ne;
  database.expression_labels = expressions;
  const Eigen::Index rows = resampler.grid ().numVertices ();
  const Eigen::Index needed = resampler.numTemplateVertices ();
  database.grid_shapes.setZero (rows, 3 * static_cast<Eigen::Index> (ni) * ne);
  std::vector<std::pair<std::pair<int, int>, const RegisteredShapeFile*>> work (cells.begin (), cells.end ());
  detail::ProgressReporter bar (progress, "loading", work.size (), "meshes");
  // Every mesh is tried; the first failure is reported for all (one message, one exception type).
  std::string failure;
  std::mutex failure_mutex;
  detail::parallelFor (work.size (), threads, [&] (std::size_t k) {
    const auto [cell, file] = work[k];
    try {
      const Mesh mesh = loadMesh (file->path);
      if (mesh.numVertices () < needed)
        throw FileError (file->path, "has " + std::to_string (mesh.numVertices ()) + " vertices; the registration template has " +
                                       std::to_string (needed));
      database.grid_shapes.middleCols (3 * (static_cast<Eigen::Index> (cell.first) * ne + cell.second), 3) =
        resampler.resample (Eigen::Matrix3Xd (mesh.vertices.leftCols (needed))).transpose ();
    }
    catch (const std::exception& error) {
      std::lock_guard<std::mutex> lock (failure_mutex);
      if (failure.empty ())
        failure = error.what ();
    }
    bar.advance ();
  });
  if (!failure.empty ())
    throw InvalidInputError (failure);

  if (!missing.empty ()) {
    // Additive fill: identity mean + expression mean - overall mean over the cells present.
    Eigen::MatrixXd identity_sum = Eigen::MatrixXd::Zero (rows, 3 * ni), expression_sum = Eigen::MatrixXd::Zero (rows, 3 * ne);
    Eigen::MatrixXd total = Eigen::MatrixXd::Zero (rows, 3);
    std::vector<int> identity_count (ni, 0), expression_count (ne, 0);
    for (const auto& [cell, file] : cells) {
      (void) file;
      const auto shape = database.grid_shapes.middleCols (3 * (static_cast<Eigen::Index> (cell.first) * ne + cell.second), 3);
      identity_sum.middleCols (3 * cell.first, 3) += shape;
      expression_sum.middleCols (3 * cell.second, 3) += shape;
      total += shape;
      ++identity_count[cell.first];
      ++expression_count[cell.second];
    }
    for (const auto& [i, e] : missing) {
      if (identity_count[i] == 0 || expression_count[e] == 0)
        throw InvalidInputError ("cannot impute identity " + identities[i] + " / expression " + expressions[e] +
                                 ": its identity or expression has no mesh at all");
      database.grid_shapes.middleCols (3 * (static_cast<Eigen::Index> (i) * ne + e), 3) =
        identity_sum.middleCols (3 * i, 3) / identity_count[i] + expression_sum.middleCols (3 * e, 3) / expression_count[e] -
        total / static_cast<double> (cells.size ());
      if (report)
        report->push_back ("imputed " + identities[i] + "/" + expressions[e] + " (additive: identity mean + expression mean - mean)");
    }
  }
  return database;
}

} // namespace mlwave
} // namespace pcl
