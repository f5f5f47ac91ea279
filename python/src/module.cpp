// pcl_mlwave._core: the compiled half of the Python package pcl_mlwave (pcl_mlwave/__init__.py re-exports it).
#include "bindings.h"
#include "errors.h"

PYBIND11_MODULE (_core, m)
{
  m.doc () = "pcl_mlwave: the multilinear wavelet face model (Brunton, Bolkart, Wuhrer, ECCV 2014), fitting and "
             "tracking, numpy in and out.";
  m.attr ("__version__") = MLW_VERSION;
  mlw_python::bindErrors (m);
  mlw_python::bindIo (m);
  mlw_python::bindModel (m);
  mlw_python::bindFitting (m);
  mlw_python::bindTracking (m);
}
