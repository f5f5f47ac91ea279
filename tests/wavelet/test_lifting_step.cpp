#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/wavelet/lifting_step.h>

#include "subdivision_meshes.h"
#include "test_support.h"

using namespace pcl::mlwave;

namespace {

/** rows 0..2 even, 3..5 odd: x3 <- 2 x3 + 0.5 x0 - 0.25 x1, x5 <- -0.5 x5 + x0 + x2. */
LiftingStep
sampleStep ()
{
  LiftingStep step ("sample");
  step.addTarget (3, 2.0, {{0, 0.5}, {1, -0.25}});
  step.addTarget (5, -0.5, {{0, 1.0}, {2, 0.75}, {2, 0.25}});  // repeated source merges to 1.0
  return step;
}

} // namespace

TEST (LiftingStep, AppliesTheLocalUpdateToEveryColumn)
{
  const LiftingStep step = sampleStep ();
  Eigen::MatrixXd data = test::randomMatrix (6, 7, 1);
  const Eigen::MatrixXd before = data;
  step.apply (data);
  for (Eigen::Index c = 0; c < 7; ++c) {
    EXPECT_DOUBLE_EQ (data (3, c), 2.0 * before (3, c) + 0.5 * before (0, c) - 0.25 * before (1, c));
    EXPECT_DOUBLE_EQ (data (5, c), -0.5 * before (5, c) + before (0, c) + before (2, c));
    for (Eigen::Index r : {0, 1, 2, 4})
      EXPECT_EQ (data (r, c), before (r, c));
  }
  EXPECT_EQ (step.numWeights (), 4u);
  EXPECT_EQ (step.rowsNeeded (), 6);
}

TEST (LiftingStep, InverseUndoesApplyExactlyAndTransposeIsTheMatrixTranspose)
{
  const LiftingStep step = sampleStep ();
  Eigen::MatrixXd data = test::randomMatrix (6, 5, 2);
  const Eigen::MatrixXd before = data;
  step.apply (data);
  step.applyInverse (data);
  EXPECT_LT ((data - before).cwiseAbs ().maxCoeff (), 1e-15);

  const Eigen::MatrixXd matrix (step.toSparseMatrix (6));
  Eigen::MatrixXd forward = before;
  step.apply (forward);
  EXPECT_LT ((forward - matrix * before).cwiseAbs ().maxCoeff (), 1e-15);
  Eigen::MatrixXd transposed = before;
  step.applyTranspose (transposed);
  EXPECT_LT ((transposed - matrix.transpose () * before).cwiseAbs ().maxCoeff (), 1e-15);
}

TEST (LiftingStep, RejectsStepsThatCouldNotBeInvertedInPlace)
{
  LiftingStep step ("bad");
  step.addTarget (3, 1.0, {{0, 0.5}});
  EXPECT_THROW (step.addTarget (4, 0.0, {{1, 1.0}}), InvalidInputError);        // zero scale
  EXPECT_THROW (step.addTarget (3, 1.0, {{1, 1.0}}), InvalidInputError);        // repeated target
  EXPECT_THROW (step.addTarget (0, 1.0, {{1, 1.0}}), InvalidInputError);        // target already a source
  EXPECT_THROW (step.addTarget (4, 1.0, {{3, 1.0}}), InvalidInputError);        // source already a target
  EXPECT_THROW (step.addTarget (4, 1.0, {{4, 1.0}}), InvalidInputError);        // its own source
  EXPECT_THROW (step.addTarget (-1, 1.0, {}), InvalidInputError);
  Eigen::MatrixXd too_small = Eigen::MatrixXd::Zero (3, 1);
  EXPECT_THROW (step.apply (too_small), InvalidInputError);
}
