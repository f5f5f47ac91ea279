#include <pcl/mlwave/io/wrl_io.h>
#include <pcl/mlwave/model/registered_database.h>

#include "test_support.h"

using namespace pcl::mlwave;
using Kind = FileError::Location;

namespace {
/** A registered "face": a gently curved 12 x 12 quad patch, displaced per identity and expression. */
Mesh
registeredShape (double identity, double expression)
{
  Mesh mesh;
  const int n = 12;
  mesh.vertices.resize (3, (n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = -40 + 80.0 * i / n, y = -40 + 80.0 * j / n;
      mesh.vertices.col (j * (n + 1) + i) << x, y, 100.0 - 0.004 * (x * x + y * y) + identity * x / 40.0 + expression * y / 40.0;
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      mesh.faces.add ({a, a + 1, a + n + 2, a + n + 1});
    }
  return mesh;
}

/** Writes identities x expressions meshes in the BU-3DFE layout, leaving out \a skip ("F0002_HA01"). */
void
writeBu3dfeFolder (const test::ScratchDir& dir, const std::string& skip = "")
{
  const char* expressions[] = {"NE00", "HA01", "SU04"};
  for (int i = 1; i <= 3; ++i) {
    char subject[8];
    std::snprintf (subject, sizeof (subject), "F%04d", i);
    std::filesystem::create_directories (dir.path () / subject);
    for (int e = 0; e < 3; ++e) {
      if (skip == std::string (subject) + "_" + expressions[e])
        continue;
      saveWrl ((dir.path () / subject / (std::string (subject) + "_" + expressions[e] + "WH_F3D.wrl")).string (),
               registeredShape (i, e * 2.0));
    }
  }
}
} // namespace

TEST (RegisteredDatabase, Bu3dfeFolderGivesSortedIdentitiesAndNeutralFirst)
{
  test::ScratchDir dir;
  writeBu3dfeFolder (dir);
  const std::vector<RegisteredShapeFile> files = scanBu3dfeFolder (dir.path ().string ());
  ASSERT_EQ (files.size (), 9u);
  EXPECT_EQ (files[0].identity, "F0001");
  EXPECT_EQ (files[0].expression, "HA01");
  const GridResampler resampler (registeredShape (0, 0), GridSize::forLevel (2));
  const TrainingDatabase database = resampleRegisteredDatabase (files, resampler, false);
  EXPECT_EQ (database.identities, 3);
  EXPECT_EQ (database.expression_labels, (std::vector<std::string> {"NE00", "HA01", "SU04"}));
  // Identity 2 (F0003), expression SU04 resampled equals resampling that mesh directly.
  const Eigen::Matrix3Xd direct = resampler.resample (registeredShape (3, 4.0));
  EXPECT_LT ((database.grid_shapes.middleCols (3 * (2 * 3 + 2), 3).transpose () - direct).cwiseAbs ().maxCoeff (), 1e-12);
}

TEST (RegisteredDatabase, MissingCellIsAnErrorOrImputedAdditivelyWithAReport)
{
  test::ScratchDir dir;
  writeBu3dfeFolder (dir, "F0002_HA01");
  const std::vector<RegisteredShapeFile> files = scanBu3dfeFolder (dir.path ().string ());
  const GridResampler resampler (registeredShape (0, 0), GridSize::forLevel (2));
  try {
    resampleRegisteredDatabase (files, resampler, false);
    FAIL () << "expected an error naming the missing cell";
  }
  catch (const InvalidInputError& error) {
    EXPECT_NE (std::string (error.what ()).find ("F0002/HA01"), std::string::npos) << error.what ();
  }
  std::vector<std::string> report;
  const TrainingDatabase database = resampleRegisteredDatabase (files, resampler, true, &report);
  ASSERT_EQ (report.size (), 1u);
  EXPECT_NE (report[0].find ("F0002/HA01"), std::string::npos);
  // The shapes are additive in identity and expression, so the additive fill is exact.
  const Eigen::Matrix3Xd truth = resampler.resample (registeredShape (2, 2.0));
  EXPECT_LT ((database.grid_shapes.middleCols (3 * (1 * 3 + 1), 3).transpose () - truth).cwiseAbs ().maxCoeff (), 1e-9);
}

TEST (RegisteredDatabase, ManifestRowsAreRelativeToTheManifestAndCheckedPerLine)
{
  test::ScratchDir dir;
  writeBu3dfeFolder (dir);
  const std::string manifest = dir.write ("list.csv", "mesh,identity,expression\nF0001/F0001_NE00WH_F3D.wrl,a,NE00\n"
                                                       "F0002/F0002_NE00WH_F3D.wrl,b,NE00\n");
  const std::vector<RegisteredShapeFile> files = loadShapeManifest (manifest);
  ASSERT_EQ (files.size (), 2u);
  EXPECT_TRUE (std::filesystem::exists (files[1].path));
  MLW_EXPECT_FILE_ERROR (loadShapeManifest (dir.write ("bad.csv", "mesh,identity,expression\nonly,two\n")),
                         "bad.csv:2: expected 'mesh,identity,expression'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (loadShapeManifest (dir.write ("head.csv", "file,who\n")), "head.csv:1: the header", Kind::Line);
  MLW_EXPECT_FILE_ERROR (scanBu3dfeFolder (dir.file ("nowhere")), "not a folder", Kind::None);
}
