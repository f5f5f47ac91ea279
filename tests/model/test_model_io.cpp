#include <pcl/mlwave/io/face_template_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/model/multilinear_wavelet_trainer.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>

#include "test_support.h"

using namespace pcl::mlwave;
using Kind = FileError::Location;

namespace {
MultilinearWaveletModel
smallModel (WaveletBasis basis = WaveletBasis::Linear)
{
  const auto hierarchy = SubdivisionHierarchyFactory::regularGrid (3, 4, 2);
  const GridSize grid {9, 13};
  Eigen::Matrix3Xd neutral (3, grid.numVertices ());
  std::vector<std::uint8_t> mask (117, 0);
  mask[5] = 1;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c)
      neutral.col (grid.index (r, c)) << c * 10.0, -r * 10.0, 0.0;
  auto face_template = std::make_shared<FaceTemplate> (grid, neutral, mask);
  face_template->addLandmark ("nose_tip", {{60, 0.5}, {61, 0.5}});
  Eigen::MatrixXd shapes = Eigen::MatrixXd::Random (117, 3 * 4 * 3) * 5.0;
  MultilinearWaveletTrainer::Options options;
  options.basis = basis;
  MultilinearWaveletModel model = MultilinearWaveletTrainer (hierarchy, face_template).train (shapes, 4, 3, options);
  model.setUnit (LengthUnit::Millimetre);
  return model;
}
} // namespace

TEST (ModelIo, RoundTripKeepsEverythingToFloatPrecision)
{
  for (WaveletBasis basis : {WaveletBasis::Linear, WaveletBasis::Cubic}) {
    const MultilinearWaveletModel model = smallModel (basis);
    const std::string bytes = formatModel (model);
    const MultilinearWaveletModel back = parseModel (bytes, "m.mlw");
    EXPECT_EQ (back.getBasis (), basis);
    EXPECT_EQ (back.identityRank (), 3);
    EXPECT_EQ (back.numTrainingIdentities (), 4);
    EXPECT_EQ (back.getMetadata (), model.getMetadata ());
    EXPECT_EQ (back.getFaceTemplate (), model.getFaceTemplate ());
    EXPECT_TRUE (back.getCoefficients ().core.isApprox (model.getCoefficients ().core, 1e-6));
    EXPECT_LT ((back.meanShape () - model.meanShape ()).cwiseAbs ().maxCoeff (), 1e-4);  // mm
    EXPECT_EQ (formatModel (back), bytes);  // float32 values are a fixed point of the format
  }
}

TEST (ModelIo, FileRoundTripPlainAndGzip)
{
  test::ScratchDir dir;
  const MultilinearWaveletModel model = smallModel ();
  saveModel (dir.file ("m.mlw"), model);
  saveModel (dir.file ("m.mlw.gz"), model);
  EXPECT_EQ (formatModel (loadModel (dir.file ("m.mlw"))), formatModel (loadModel (dir.file ("m.mlw.gz"))));
}

TEST (ModelIo, RejectsForeignTruncatedCorruptAndFutureFiles)
{
  const std::string bytes = formatModel (smallModel ());
  MLW_EXPECT_FILE_ERROR (parseModel ("", "e.mlw"), "empty file", Kind::ByteOffset);
  MLW_EXPECT_FILE_ERROR (parseModel (formatFaceTemplate (smallModel ().getFaceTemplate ()), "t.mlw"), "bad magic",
                         Kind::ByteOffset);
  MLW_EXPECT_FILE_ERROR (parseModel (bytes.substr (0, bytes.size () / 2), "cut.mlw"), "truncated", Kind::ByteOffset);
  std::string flipped = bytes;
  flipped[bytes.size () / 2] = static_cast<char> (flipped[bytes.size () / 2] ^ 0x10);
  MLW_EXPECT_FILE_ERROR (parseModel (flipped, "flip.mlw"), "checksum mismatch", Kind::ByteOffset);
  std::string future = bytes;
  future[8] = 2;
  MLW_EXPECT_FILE_ERROR (parseModel (future, "v2.mlw"), "unsupported pcl_mlwave model file version 2", Kind::ByteOffset);
  MLW_EXPECT_FILE_ERROR (parseModel (bytes + "x", "tail.mlw"), "unexpected bytes", Kind::ByteOffset);
  test::ScratchDir dir;
  MLW_EXPECT_FILE_ERROR (loadModel (dir.file ("none.mlw")), "cannot open", Kind::None);
}
