#include "errors.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/automatic_initialisation.h>

namespace mlw_python {

namespace py = pybind11;
using pcl::mlwave::FileError;

namespace {

// Owned by the module for the interpreter's lifetime (the module holds a reference too).
PyObject* mlw_error = nullptr;
PyObject* file_error = nullptr;
PyObject* invalid_input_error = nullptr;
PyObject* no_face_error = nullptr;

PyObject*
newException (py::module_& module, const char* name, const char* doc, py::tuple bases)
{
  const std::string qualified = std::string ("pcl_mlwave.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc (qualified.c_str (), doc, bases.ptr (), nullptr);
  if (type == nullptr)
    throw py::error_already_set ();
  module.add_object (name, py::reinterpret_borrow<py::object> (type));
  return type;
}

void
raiseFileError (const FileError& error)
{
  py::object instance = py::reinterpret_borrow<py::object> (file_error) (error.what ());
  instance.attr ("file") = error.getFile ();
  instance.attr ("message") = error.getMessage ();
  instance.attr ("line") = error.getLocationKind () == FileError::Location::Line ? py::cast (error.getLocation ()) : py::none ();
  instance.attr ("byte_offset") =
    error.getLocationKind () == FileError::Location::ByteOffset ? py::cast (error.getLocation ()) : py::none ();
  PyErr_SetObject (file_error, instance.ptr ());
}

} // namespace

void
bindErrors (py::module_& module)
{
  mlw_error = newException (module, "MlwError", "Base of every error pcl_mlwave raises (C++ MlwException).",
                            py::make_tuple (py::handle (PyExc_RuntimeError)));
  file_error = newException (module, "FileError",
                             "A file could not be read or written, or its content is malformed. str() names the file "
                             "and the place ('scan.obj:12: ...', 'model.mlw@byte 1024: ...'); attributes: file, "
                             "message, line (or None), byte_offset (or None).",
                             py::make_tuple (py::handle (mlw_error), py::handle (PyExc_OSError)));
  invalid_input_error = newException (module, "InvalidInputError",
                                      "Arguments that cannot be honoured: wrong sizes, too few landmarks, bad options.",
                                      py::make_tuple (py::handle (mlw_error), py::handle (PyExc_ValueError)));
  no_face_error = newException (module, "NoFaceError",
                                "A fit without landmarks found no face on the scan, or no pose it could trust (mlw_fit "
                                "exits 5 for the same); the message says which check failed.",
                                py::make_tuple (py::handle (invalid_input_error)));
  py::register_exception_translator ([] (std::exception_ptr pointer) {
    try {
      if (pointer)
        std::rethrow_exception (pointer);
    }
    catch (const FileError& error) {
      raiseFileError (error);
    }
    catch (const pcl::mlwave::NoFaceError& error) {
      PyErr_SetString (no_face_error, error.what ());
    }
    catch (const pcl::mlwave::InvalidInputError& error) {
      PyErr_SetString (invalid_input_error, error.what ());
    }
    catch (const pcl::mlwave::MlwException& error) {
      PyErr_SetString (mlw_error, error.what ());
    }
  });
}

} // namespace mlw_python
