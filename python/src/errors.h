#pragma once
// The library's exceptions as Python exception classes, with the same messages:
//   MlwError (RuntimeError)           <- pcl::mlwave::MlwException
//   FileError (MlwError, OSError)     <- pcl::mlwave::FileError; attributes file, message, line, byte_offset
//   InvalidInputError (MlwError, ValueError) <- pcl::mlwave::InvalidInputError
//   NoFaceError (InvalidInputError)   <- pcl::mlwave::NoFaceError (a fit without landmarks found no face)

#include <pybind11/pybind11.h>

namespace mlw_python {

/** Creates the classes in \a module and registers the translator of the C++ exceptions. */
void bindErrors (pybind11::module_& module);

} // namespace mlw_python
