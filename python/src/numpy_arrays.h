#pragma once
// numpy <-> Eigen at the binding boundary. Points are (N, 3) float64 arrays: C order, which is exactly the memory of an
// Eigen 3 x N column-major matrix, so results are handed out without copying (the array owns the moved matrix, or
// views an object that keeps it alive). Inputs are checked with errors that name the argument: a TypeError for a
// dtype that is not a real number (integers are converted), InvalidInputError (a ValueError) for a wrong shape.

#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/common/polygon_list.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace mlw_python {

namespace py = pybind11;

/** The (N, 3) array owning \a points (moved, no copy). */
py::array pointsToNumpy (Eigen::Matrix3Xd points);

/** A read-only (N, 3) view of \a points, kept alive by \a owner. */
py::array pointsView (const Eigen::Matrix3Xd& points, py::handle owner);

/** A read-only (rows, cols) view (Fortran order) of \a matrix, kept alive by \a owner. */
py::array matrixView (const Eigen::MatrixXd& matrix, py::handle owner);

/** A read-only (n,) view of \a vector, kept alive by \a owner. */
py::array vectorView (const Eigen::VectorXd& vector, py::handle owner);

/** The (rows, cols) array owning \a matrix (moved, no copy). */
py::array matrixToNumpy (Eigen::MatrixXd matrix);

/** A copy of \a values as a 1-D array of \a T. */
template <typename T> py::array_t<T>
vectorToNumpy (const std::vector<T>& values)
{
  py::array_t<T> array (static_cast<py::ssize_t> (values.size ()));
  std::copy (values.begin (), values.end (), array.mutable_data ());
  return array;
}

/** Polygons as an (F, k) int32 array when all have k corners (an (0, 3) array when there are none), else a list of
  * 1-D int32 arrays. */
py::object facesToNumpy (const pcl::mlwave::PolygonList& faces);

/** \a object as (N, 3) points; \a name is the argument's name in error messages. */
Eigen::Matrix3Xd pointsFromNumpy (py::handle object, const std::string& name);

/** \a object as a (rows, cols) matrix; a negative \a rows or \a cols accepts any size there. */
Eigen::MatrixXd matrixFromNumpy (py::handle object, const std::string& name, Eigen::Index rows, Eigen::Index cols);

/** \a object as an (F, k) integer array or a sequence of integer sequences (None: no polygons); the indices are
  * checked by Mesh::validate where the mesh is used. */
pcl::mlwave::PolygonList facesFromNumpy (py::handle object, const std::string& name);

/** \a object as a 1-D array of \a size values, each 0 or 1. */
std::vector<std::uint8_t> maskFromNumpy (py::handle object, const std::string& name, Eigen::Index size);

/** A mapping {name: (x, y, z)} (mm; None: empty) as a LandmarkSet. */
pcl::mlwave::LandmarkSet landmarksFromPython (py::handle object, const std::string& name);

/** {name: array (3,)} in the set's order. */
py::dict landmarksToPython (const pcl::mlwave::LandmarkSet& landmarks);

} // namespace mlw_python
