// Explicit instantiations for the common point types (other types: define PCL_NO_PRECOMPILE).
#include <pcl/mlwave/registration/impl/multilinear_wavelet_registration.hpp>

#include <pcl/point_types.h>

PCL_INSTANTIATE_MultilinearWaveletRegistration (pcl::PointXYZ)
PCL_INSTANTIATE_MultilinearWaveletRegistration (pcl::PointNormal)
PCL_INSTANTIATE_MultilinearWaveletRegistration (pcl::PointXYZRGBNormal)
