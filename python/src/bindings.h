#pragma once
// One function per part of the module; module.cpp calls them in order (errors first: the others raise them).

#include <pybind11/pybind11.h>

namespace mlw_python {

void bindIo (pybind11::module_& module);
void bindModel (pybind11::module_& module);
void bindFitting (pybind11::module_& module);
void bindTracking (pybind11::module_& module);

} // namespace mlw_python
