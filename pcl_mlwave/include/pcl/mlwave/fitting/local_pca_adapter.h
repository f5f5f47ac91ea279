#pragma once

#include <pcl/mlwave/model/local_wavelet_pca.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

namespace pcl {
namespace mlwave {

/** \brief Expression \a expression of \a pca as a MultilinearWaveletModel, so that MultilinearWaveletFitter fits
  * the local wavelet PCA baseline with the very schedule, terms and prior it uses for the MLW model.
  *
  * The local PCA coefficient s_c = mean_ec + C_ec w_c is a multilinear coefficient with m2 = 3, m3 = 1:
  * core (k, j2, 0) = C_ec (k, j2) (the same column-major layout), identity weights w_c with mean 0 and spread
  * stddev_ec, and an expression weight held at 1 (expression mean 1, spread 0: the fitter keeps a block whose
  * spreads are all zero constant). The model shares the PCA's hierarchy and template; it records one
  * training expression. Throws InvalidInputError for an expression index out of range.
  */
MultilinearWaveletModel
localPcaAsMultilinearWavelet (const LocalWaveletPca& pca, int expression);

} // namespace mlwave
} // namespace pcl
