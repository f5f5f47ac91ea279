#include "numpy_arrays.h"

#include <pcl/mlwave/common/exceptions.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <sstream>

namespace mlw_python {

using pcl::mlwave::InvalidInputError;
using pcl::mlwave::LandmarkSet;
using pcl::mlwave::PolygonList;

namespace {

template <typename T> py::capsule
ownerOf (T* object)
{
  return py::capsule (object, [] (void* p) { delete static_cast<T*> (p); });
}

std::string
typeName (py::handle object)
{
  return py::str (py::type::handle_of (object).attr ("__name__"));
}

std::string
shapeText (const py::array& array)
{
  std::ostringstream out;
  out << '(';
  for (py::ssize_t d = 0; d < array.ndim (); ++d)
    out << (d > 0 ? ", " : "") << array.shape (d);
  out << (array.ndim () == 1 ? ",)" : ")");
  return out.str ();
}

/** \a object as a numpy array of real numbers (integers only when \a integers); a TypeError otherwise. */
py::array
numericArray (py::handle object, const std::string& name, bool integers, bool booleans = false)
{
  if (object.is_none ())
    throw py::type_error (name + ": expected an array, got None");
  py::array array = py::array::ensure (object);
  if (!array)
    throw py::type_error (name + ": expected an array of numbers, got " + typeName (object) +
                          " that numpy cannot read as one (ragged or non-numeric)");
  const char kind = array.dtype ().kind ();
  const bool ok = kind == 'i' || kind == 'u' || (!integers && kind == 'f') || (booleans && kind == 'b');
  if (!ok)
    throw py::type_error (name + ": dtype " + std::string (py::str (array.dtype ())) + " is not " +
                          (integers ? "an integer type" : "a real number type (float or integer)"));
  return array;
}

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/** The float64 C-order copy of a 2-D real array, as an Eigen row-major map source. */
py::array_t<double, py::array::c_style | py::array::forcecast>
asDoubles (const py::array& array)
{
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure (array);
}

} // namespace

py::array
pointsToNumpy (Eigen::Matrix3Xd points)
{
  auto* owned = new Eigen::Matrix3Xd (std::move (points));
  const py::ssize_t n = owned->cols ();
  return py::array_t<double> ({n, py::ssize_t (3)}, {py::ssize_t (3 * sizeof (double)), py::ssize_t (sizeof (double))},
                              owned->data (), ownerOf (owned));
}

py::array
matrixToNumpy (Eigen::MatrixXd matrix)
{
  auto* owned = new Eigen::MatrixXd (std::move (matrix));
  const py::ssize_t rows = owned->rows (), cols = owned->cols ();
  return py::array_t<double> ({rows, cols}, {py::ssize_t (sizeof (double)), py::ssize_t (rows * sizeof (double))},
                              owned->data (), ownerOf (owned));
}

namespace {

py::array
readOnly (py::array array)
{
  py::detail::array_proxy (array.ptr ())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

} // namespace

py::array
pointsView (const Eigen::Matrix3Xd& points, py::handle owner)
{
  const py::ssize_t n = points.cols ();
  return readOnly (py::array_t<double> ({n, py::ssize_t (3)},
                                        {py::ssize_t (3 * sizeof (double)), py::ssize_t (sizeof (double))},
                                        points.data (), owner));
}

py::array
matrixView (const Eigen::MatrixXd& matrix, py::handle owner)
{
  const py::ssize_t rows = matrix.rows (), cols = matrix.cols ();
  return readOnly (py::array_t<double> ({rows, cols}, {py::ssize_t (sizeof (double)), py::ssize_t (rows * sizeof (double))},
                                        matrix.data (), owner));
}

py::array
vectorView (const Eigen::VectorXd& vector, py::handle owner)
{
  return readOnly (py::array_t<double> ({py::ssize_t (vector.size ())}, {py::ssize_t (sizeof (double))},
                                        vector.data (), owner));
}

py::object
facesToNumpy (const PolygonList& faces)
{
  const auto& offsets = faces.offsets ();
  const auto& indices = faces.indices ();
  const std::size_t k = faces.empty () ? 3 : offsets[1] - offsets[0];
  bool uniform = true;
  for (std::size_t f = 0; f < faces.size () && uniform; ++f)
    uniform = offsets[f + 1] - offsets[f] == k;
  if (uniform) {
    py::array_t<std::int32_t> array ({py::ssize_t (faces.size ()), py::ssize_t (k)});
    std::copy (indices.begin (), indices.end (), array.mutable_data ());
    return std::move (array);
  }
  py::list list;
  for (std::size_t f = 0; f < faces.size (); ++f) {
    py::array_t<std::int32_t> polygon (py::ssize_t (offsets[f + 1] - offsets[f]));
    std::copy (indices.begin () + static_cast<std::ptrdiff_t> (offsets[f]),
               indices.begin () + static_cast<std::ptrdiff_t> (offsets[f + 1]), polygon.mutable_data ());
    list.append (polygon);
  }
  return std::move (list);
}

Eigen::Matrix3Xd
pointsFromNumpy (py::handle object, const std::string& name)
{
  const py::array array = numericArray (object, name, false);
  if (array.ndim () != 2 || array.shape (1) != 3)
    throw InvalidInputError (name + ": expected an (N, 3) array of points, got shape " + shapeText (array));
  const auto doubles = asDoubles (array);
  Eigen::Matrix3Xd points (3, doubles.shape (0));
  if (points.size () > 0)
    std::memcpy (points.data (), doubles.data (), sizeof (double) * static_cast<std::size_t> (points.size ()));
  return points;
}

Eigen::MatrixXd
matrixFromNumpy (py::handle object, const std::string& name, Eigen::Index rows, Eigen::Index cols)
{
  const py::array array = numericArray (object, name, false);
  const bool rows_ok = array.ndim () == 2 && (rows < 0 || array.shape (0) == rows);
  const bool cols_ok = array.ndim () == 2 && (cols < 0 || array.shape (1) == cols);
  if (!rows_ok || !cols_ok)
    throw InvalidInputError (name + ": expected shape (" + (rows < 0 ? std::string ("any") : std::to_string (rows)) +
                             ", " + (cols < 0 ? std::string ("any") : std::to_string (cols)) + "), got " +
                             shapeText (array));
  const auto doubles = asDoubles (array);
  return Eigen::Map<const RowMajorMatrix> (doubles.data (), doubles.shape (0), doubles.shape (1));
}

namespace {

void
appendPolygon (PolygonList& faces, const py::array& array, const std::string& name)
{
  const auto values = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure (array);
  std::vector<int> polygon (static_cast<std::size_t> (values.size ()));
  for (py::ssize_t i = 0; i < values.size (); ++i) {
    const long long v = values.data ()[i];
    if (v < 0 || v > INT_MAX)
      throw InvalidInputError (name + ": vertex index " + std::to_string (v) + " is out of range");
    polygon[static_cast<std::size_t> (i)] = static_cast<int> (v);
  }
  faces.add (polygon.begin (), polygon.end ());
}

} // namespace

PolygonList
facesFromNumpy (py::handle object, const std::string& name)
{
  PolygonList faces;
  if (object.is_none ())
    return faces;
  py::array array = py::array::ensure (object);
  if (array && array.size () == 0)
    return faces;  // [] or an (0, k) array: no polygons
  if (array && array.ndim () == 2) {
    numericArray (array, name, true);
    if (array.shape (1) < 3)
      throw InvalidInputError (name + ": polygons need at least 3 corners, got shape " + shapeText (array));
    const auto rows = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure (array);
    const py::ssize_t k = rows.shape (1);
    faces.reserve (static_cast<std::size_t> (rows.shape (0)), static_cast<std::size_t> (rows.size ()));
    for (py::ssize_t f = 0; f < rows.shape (0); ++f) {
      int polygon[64];
      std::vector<int> large;
      int* out = polygon;
      if (k > 64) {
        large.resize (static_cast<std::size_t> (k));
        out = large.data ();
      }
      for (py::ssize_t i = 0; i < k; ++i) {
        const long long v = rows.data ()[f * k + i];
        if (v < 0 || v > INT_MAX)
          throw InvalidInputError (name + ": face " + std::to_string (f) + " has vertex index " + std::to_string (v) +
                                   ", out of range");
        out[i] = static_cast<int> (v);
      }
      faces.add (out, out + k);
    }
    return faces;
  }
  if (array && array.ndim () != 1)
    throw InvalidInputError (name + ": expected an (F, k) array or a list of index sequences, got shape " +
                             shapeText (array));
  if (!py::isinstance<py::sequence> (object) || py::isinstance<py::str> (object))
    throw py::type_error (name + ": expected an (F, k) integer array or a list of index sequences, got " +
                          typeName (object));
  const py::sequence sequence = py::reinterpret_borrow<py::sequence> (object);
  for (std::size_t f = 0; f < sequence.size (); ++f) {
    const std::string item = name + "[" + std::to_string (f) + "]";
    const py::array polygon = numericArray (sequence[f], item, true);
    if (polygon.ndim () != 1 || polygon.size () < 3)
      throw InvalidInputError (item + ": a polygon is a sequence of at least 3 vertex indices, got shape " +
                               shapeText (polygon));
    appendPolygon (faces, polygon, item);
  }
  return faces;
}

std::vector<std::uint8_t>
maskFromNumpy (py::handle object, const std::string& name, Eigen::Index size)
{
  const py::array array = numericArray (object, name, true, true);
  if (array.ndim () != 1 || array.shape (0) != size)
    throw InvalidInputError (name + ": expected shape (" + std::to_string (size) + ",), one flag per vertex, got " +
                             shapeText (array));
  const auto values = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure (array);
  std::vector<std::uint8_t> mask (static_cast<std::size_t> (size));
  for (Eigen::Index i = 0; i < size; ++i) {
    const long long v = values.data ()[i];
    if (v != 0 && v != 1)
      throw InvalidInputError (name + ": entry " + std::to_string (i) + " is " + std::to_string (v) + ", not 0 or 1");
    mask[static_cast<std::size_t> (i)] = static_cast<std::uint8_t> (v);
  }
  return mask;
}

LandmarkSet
landmarksFromPython (py::handle object, const std::string& name)
{
  LandmarkSet landmarks;
  if (object.is_none ())
    return landmarks;
  if (!py::hasattr (object, "items") || py::isinstance<py::str> (object))
    throw py::type_error (name + ": expected a mapping {name: (x, y, z)}, got " + typeName (object));
  for (const py::handle item : object.attr ("items") ()) {
    const py::tuple pair = py::reinterpret_borrow<py::tuple> (item);
    if (!py::isinstance<py::str> (pair[0]))
      throw py::type_error (name + ": landmark names must be strings, got " + typeName (pair[0]));
    const std::string key = pair[0].cast<std::string> ();
    const std::string what = name + "['" + key + "']";
    const py::array position = numericArray (pair[1], what, false);
    if (position.size () != 3 || position.ndim () != 1)
      throw InvalidInputError (what + ": expected 3 coordinates (x, y, z), got shape " + shapeText (position));
    const auto doubles = asDoubles (position);
    landmarks.add (key, Eigen::Vector3d (doubles.data ()[0], doubles.data ()[1], doubles.data ()[2]));
  }
  return landmarks;
}

py::dict
landmarksToPython (const LandmarkSet& landmarks)
{
  py::dict out;
  for (const auto& landmark : landmarks) {
    py::array_t<double> position (3);
    std::copy (landmark.position.data (), landmark.position.data () + 3, position.mutable_data ());
    out[py::str (landmark.name)] = position;
  }
  return out;
}

} // namespace mlw_python
