// Landmark mapping tables: the YAML reader, applying a table, the shipped tables, handedness.
#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/template/landmark_mapping.h>

#include "test_support.h"

#include <Eigen/Geometry>

#include <filesystem>

using namespace pcl::mlwave;
using Kind = FileError::Location;

namespace {
const char* kSmallTable = "# a comment\n"
                          "format: pcl_mlwave_landmark_mapping\n"
                          "version: 1\n"
                          "dataset: toy\n"
                          "landmarks:\n"
                          "  Nose tip: nose_tip\n"
                          "  \"Left mouth corner\": mouth_left_corner\n"
                          "  7: multipie_07\n";

std::string
shippedTable (const std::string& name)
{
  // From the source tree, not from __FILE__: that is relative to the build folder where ccache's base_dir applies.
  return (std::filesystem::path (MLW_SOURCE_DIR) / "launch_configs" / "landmarks" / name).string ();
}

std::vector<std::string>
ictLandmarkNames ()
{
  std::vector<std::string> names;
  for (const IctLandmark& landmark : ictLandmarks ())
    names.push_back (landmark.name);
  return names;
}
} // namespace

TEST (LandmarkMapping, ParsesATableInFileOrder)
{
  const LandmarkMapping mapping = parseLandmarkMapping (kSmallTable, "toy.yaml");
  EXPECT_EQ (mapping.dataset (), "toy");
  ASSERT_EQ (mapping.size (), 3u);
  EXPECT_EQ (mapping.entries ()[0], (LandmarkMapping::Entry {"Nose tip", "nose_tip"}));
  EXPECT_EQ (mapping.entries ()[2], (LandmarkMapping::Entry {"7", "multipie_07"}));
  EXPECT_EQ (*mapping.templateName ("Left mouth corner"), "mouth_left_corner");
  EXPECT_EQ (mapping.templateName ("Chin middle"), nullptr);
}

TEST (LandmarkMapping, AppliesToADataSetLandmarkSet)
{
  const LandmarkMapping mapping = parseLandmarkMapping (kSmallTable, "toy.yaml");
  LandmarkSet scan;
  scan.setUnit (LengthUnit::Millimetre);
  scan.add ("Left ear lobe", {9, 9, 9});
  scan.add ("Nose tip", {1, 2, 3});
  scan.add ("7", {4, 5, 6}, 41);
  std::vector<std::string> skipped;
  const LandmarkSet mapped = mapping.apply (scan, UnmappedLandmarks::Skip, &skipped);
  ASSERT_EQ (mapped.size (), 2u);
  EXPECT_EQ (mapped[0].name, "nose_tip");
  EXPECT_EQ (mapped[0].position, Eigen::Vector3d (1, 2, 3));
  EXPECT_EQ (mapped[1].name, "multipie_07");
  EXPECT_EQ (mapped[1].vertex_index, 41);
  EXPECT_EQ (skipped, (std::vector<std::string> {"Left ear lobe"}));
  try {
    mapping.apply (scan, UnmappedLandmarks::Reject);
    ADD_FAILURE () << "accepted an unmapped landmark";
  }
  catch (const InvalidInputError& error) {
    EXPECT_NE (std::string (error.what ()).find ("'Left ear lobe'"), std::string::npos) << error.what ();
  }
}

TEST (LandmarkMapping, NamesTemplateLandmarksThatDoNotExist)
{
  const LandmarkMapping mapping = parseLandmarkMapping (kSmallTable, "toy.yaml");
  EXPECT_NO_THROW (mapping.validateTemplateNames ({"nose_tip", "mouth_left_corner", "multipie_07", "other"}));
  try {
    mapping.validateTemplateNames ({"nose_tip"});
    ADD_FAILURE () << "accepted unknown template names";
  }
  catch (const InvalidInputError& error) {
    const std::string message = error.what ();
    EXPECT_NE (message.find ("'mouth_left_corner' (for 'Left mouth corner')"), std::string::npos) << message;
    EXPECT_NE (message.find ("'multipie_07' (for '7')"), std::string::npos) << message;
  }
}

TEST (LandmarkMapping, RejectsMalformedTablesWithTheLine)
{
  const std::string head = "format: pcl_mlwave_landmark_mapping\nversion: 1\ndataset: toy\n";
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (head + "landmarks:\n  a: b\n  a: c\n", "t.yaml"),
                         "t.yaml:6: data-set landmark 'a' is mapped twice", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (head + "landmarks:\n  a: b\n  c: b\n", "t.yaml"),
                         "t.yaml:6: template landmark 'b' is the target of both 'a' and 'c'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (head + "landmarks:\n  a: [b, c]\n", "t.yaml"), "t.yaml:5: the template name of 'a'",
                         Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (head + "landmarks: {}\n", "t.yaml"), "non-empty mapping", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (head, "t.yaml"), "missing key 'landmarks'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping ("format: other\nversion: 1\ndataset: x\nlandmarks: {a: b}\n", "t.yaml"),
                         "t.yaml:1: format must be 'pcl_mlwave_landmark_mapping'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping ("format: pcl_mlwave_landmark_mapping\nversion: 2\ndataset: x\nlandmarks: {a: b}\n", "t.yaml"),
                         "t.yaml:2: unsupported landmark mapping version '2'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (head + "landmarks:\n  a: b\n   c: d\n", "t.yaml"), "t.yaml:6: malformed YAML",
                         Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping ("[1, 2", "t.yaml"), "malformed YAML", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping ("- a\n- b\n", "t.yaml"), "must be a YAML mapping", Kind::None);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping ("", "t.yaml"), "empty: no YAML document", Kind::None);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping ("just text", "t.yaml"), "must be a YAML mapping", Kind::None);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (std::string ("a: b\0c", 6), "t.yaml"), "binary data", Kind::None);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (std::string (kSmallTable) + "---\na: b\n", "t.yaml"), "exactly one YAML document",
                         Kind::None);
  MLW_EXPECT_FILE_ERROR (loadLandmarkMapping ("/nonexistent/table.yaml"), "cannot open", Kind::None);
  // yaml-cpp's LoadAll never returns on this stream (found by fuzzing); the reader must.
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (",3}, &x", "t.yaml"), "t.yaml", Kind::None);
}

TEST (LandmarkMapping, ShippedTablesNameExistingTemplateLandmarks)
{
  const LandmarkMapping bosphorus = loadLandmarkMapping (shippedTable ("bosphorus.yaml"));
  EXPECT_EQ (bosphorus.dataset (), "bosphorus");
  EXPECT_EQ (bosphorus.size (), 22u);
  EXPECT_NO_THROW (bosphorus.validateTemplateNames (ictLandmarkNames ()));
  for (const char* label : {"Outer left eyebrow", "Middle left eyebrow", "Inner left eyebrow", "Inner right eyebrow",
                            "Middle right eyebrow", "Outer right eyebrow", "Outer left eye corner", "Inner left eye corner",
                            "Inner right eye corner", "Outer right eye corner", "Nose saddle left", "Nose saddle right",
                            "Left nose peak", "Nose tip", "Right nose peak", "Left mouth corner", "Upper lip outer middle",
                            "Right mouth corner", "Upper lip inner middle", "Lower lip inner middle", "Lower lip outer middle",
                            "Chin middle"})
    EXPECT_NE (bosphorus.templateName (label), nullptr) << label;
  const LandmarkMapping bu = loadLandmarkMapping (shippedTable ("bu3dfe_bnd.yaml"));
  EXPECT_EQ (bu.dataset (), "bu3dfe_bnd");
  EXPECT_NO_THROW (bu.validateTemplateNames (ictLandmarkNames ()));
  for (const LandmarkMapping::Entry& entry : bu.entries ()) {
    const int row = std::stoi (entry.first);
    EXPECT_GE (row, 0);
    EXPECT_LE (row, 82);
  }
  EXPECT_EQ (*bu.templateName ("0"), "eye_right_inner_corner");
  EXPECT_EQ (*bu.templateName ("75"), "chin_middle");
}

TEST (LandmarkMapping, HandednessTellsMirroredSetsApart)
{
  LandmarkSet reference;
  reference.add ("a", {30, 40, 90});
  reference.add ("b", {-30, 40, 90});
  reference.add ("c", {0, 0, 130});
  reference.add ("d", {0, -50, 105});
  reference.add ("e", {25, -30, 100});
  LandmarkSet moved, mirrored, flat;
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd (0.7, Eigen::Vector3d (1, 2, 3).normalized ()).toRotationMatrix ();
  for (const Landmark& landmark : reference) {
    moved.add (landmark.name, 1.3 * rotation * landmark.position + Eigen::Vector3d (5, -7, 11));
    mirrored.add (landmark.name, Eigen::Vector3d (-landmark.position.x (), landmark.position.y (), landmark.position.z ()));
    flat.add (landmark.name, Eigen::Vector3d (landmark.position.x (), landmark.position.y (), 0.0));
  }
  EXPECT_EQ (compareHandedness (moved, reference), Handedness::Same);
  EXPECT_EQ (compareHandedness (mirrored, reference), Handedness::Mirrored);
  EXPECT_EQ (compareHandedness (flat, reference), Handedness::Undetermined);
  LandmarkSet three;
  three.add ("a", {1, 0, 0});
  three.add ("b", {0, 1, 0});
  three.add ("c", {0, 0, 1});
  EXPECT_EQ (compareHandedness (three, reference), Handedness::Undetermined);
}

TEST (LandmarkMapping, KnowsTheLabelsItLeavesOutOnPurposeApartFromMisspellings)
{
  const std::string table = std::string (kSmallTable) + "unmapped: [Left ear lobe, \"8\"]\n";
  const LandmarkMapping mapping = parseLandmarkMapping (table, "toy.yaml");
  EXPECT_EQ (mapping.unmapped (), (std::vector<std::string> {"Left ear lobe", "8"}));
  EXPECT_TRUE (mapping.knows ("Nose tip"));
  EXPECT_TRUE (mapping.knows ("Left ear lobe"));
  EXPECT_FALSE (mapping.knows ("Nose tipp"));
  EXPECT_EQ (mapping.templateName ("Left ear lobe"), nullptr);
  EXPECT_FALSE (mapping == parseLandmarkMapping (kSmallTable, "toy.yaml"));
  // Malformed lists: not a list, a name both mapped and unmapped, a name twice.
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (std::string (kSmallTable) + "unmapped: Left ear lobe\n", "a.yaml"),
                         "a.yaml:9: unmapped must be a list", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (std::string (kSmallTable) + "unmapped: [Nose tip]\n", "b.yaml"),
                         "b.yaml:9: data-set landmark 'Nose tip' is mapped and listed unmapped", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseLandmarkMapping (std::string (kSmallTable) + "unmapped: [x, x]\n", "c.yaml"),
                         "c.yaml:9: data-set landmark 'x' is listed unmapped twice", Kind::Line);
  LandmarkMapping built ("toy");
  built.add ("a", "b");
  EXPECT_THROW (built.addUnmapped ("a"), InvalidInputError);
  built.addUnmapped ("c");
  EXPECT_THROW (built.add ("c", "d"), InvalidInputError);
}

TEST (LandmarkMapping, ShippedTablesKnowEveryLabelOfTheirDataSet)
{
  const LandmarkMapping bosphorus = loadLandmarkMapping (shippedTable ("bosphorus.yaml"));
  EXPECT_TRUE (bosphorus.knows ("Left ear lobe"));
  EXPECT_TRUE (bosphorus.knows ("Right ear lobe"));
  EXPECT_FALSE (bosphorus.knows ("Bogus label"));
  EXPECT_EQ (bosphorus.size () + bosphorus.unmapped ().size (), 24u);
  // BU .bnd rows are named "0".."82" by the reader: all known, twelve of them mapped.
  const LandmarkMapping bnd = loadLandmarkMapping (shippedTable ("bu3dfe_bnd.yaml"));
  for (int row = 0; row < 83; ++row)
    EXPECT_TRUE (bnd.knows (std::to_string (row))) << row;
  EXPECT_FALSE (bnd.knows ("83"));
  EXPECT_EQ (bnd.size (), 12u);
}
