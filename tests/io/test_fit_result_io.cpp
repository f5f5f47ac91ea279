#include "test_support.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/fit_result_io.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

namespace {

using namespace pcl::mlwave;

/** Expects \a parse to throw a FileError whose message holds both \a place and \a problem. */
template <typename Parse> void
expectFileError (Parse parse, const std::string& place, const std::string& problem)
{
  try {
    parse ();
    ADD_FAILURE () << "expected a FileError about " << problem;
  }
  catch (const FileError& error) {
    EXPECT_NE (std::string (error.what ()).find (place), std::string::npos) << error.what ();
    EXPECT_NE (std::string (error.what ()).find (problem), std::string::npos) << error.what ();
  }
}

TEST (FitWeightsFile, RoundTripsExactlyAndHasTheDocumentedLayout)
{
  FitWeights weights;
  weights.identity = Eigen::MatrixXd::Random (3, 5);
  weights.expression = Eigen::MatrixXd::Random (2, 5);
  weights.identity (0, 0) = 0.1;
  weights.expression (1, 4) = -1.0 / 3.0;
  const std::string text = formatFitWeights (weights);
  EXPECT_EQ (text.rfind ("# pcl_mlwave fitted weights", 0), 0u);
  EXPECT_NE (text.find ("\nformat pcl_mlwave_fit_weights 1\nsize 5 3 2\n0 0.1 "), std::string::npos);
  const FitWeights back = parseFitWeights (text, "w.txt");
  EXPECT_EQ (back.identity, weights.identity);
  EXPECT_EQ (back.expression, weights.expression);

  pcl::mlwave::test::ScratchDir dir;
  const std::string path = dir.file ("w.weights.txt.gz");
  saveFitWeights (path, weights);
  EXPECT_EQ (loadFitWeights (path).identity, weights.identity);
}

TEST (FitWeightsFile, BadFilesNameTheFileAndLine)
{
  expectFileError ([&] { return parseFitWeights ("format other 1\n", "w.txt"); }, "w.txt:1", "not a pcl_mlwave_fit_weights");
  expectFileError ([&] { return parseFitWeights ("format pcl_mlwave_fit_weights 1\nsize 2 1 1\n0 1 2\n", "w.txt"); }, "w.txt",
                         "too short");
  expectFileError ([&] { return parseFitWeights ("format pcl_mlwave_fit_weights 1\nsize 2 1 1\n0 1 2\n1 1 nan\n   \n   \n", "w.txt"); },
                   "w.txt:4", "expression weight");
  expectFileError ([&] { return parseFitWeights ("format pcl_mlwave_fit_weights 1\nsize 2 1 1\n1 1 2\n0 1 1\n      \n    \n", "w.txt"); },
                   "w.txt:3", "in order");
  expectFileError ([&] { return parseFitWeights ("format pcl_mlwave_fit_weights 2\n", "w.txt"); }, "w.txt:1", "version");
  EXPECT_THROW (formatFitWeights ({Eigen::MatrixXd (3, 2), Eigen::MatrixXd (3, 3)}), InvalidInputError);
}

TEST (SimilarityFile, RoundTripsExactlyAndChecksTheRotation)
{
  SimilarityTransform transform;
  transform.scale = 1.0 / 3.0;
  transform.rotation = Eigen::AngleAxisd (0.7, Eigen::Vector3d (1, 2, 3).normalized ()).toRotationMatrix ();
  transform.translation = Eigen::Vector3d (0.1, -2.5, 1e-7);
  const SimilarityTransform back = parseSimilarity (formatSimilarity (transform), "t.txt");
  EXPECT_EQ (back.scale, transform.scale);
  EXPECT_EQ (back.rotation, transform.rotation);
  EXPECT_EQ (back.translation, transform.translation);

  std::string text = formatSimilarity (transform);
  const std::size_t rotation = text.find ("\nrotation ");
  text.replace (rotation, 10, "\nrotation 2 ");
  expectFileError ([&] { return parseSimilarity (text, "t.txt"); }, "t.txt:", "rotation");
  expectFileError ([&] { return parseSimilarity ("format pcl_mlwave_similarity 1\nscale -1\n", "t.txt"); }, "t.txt:2", "positive");
  expectFileError ([&] { return parseSimilarity ("format pcl_mlwave_similarity 1\nscale 1\n", "t.txt"); }, "t.txt", "rotation");
}

} // namespace
