// Writes the fitting tests' small landmarked model (tests/fitting/small_model.h: a 9 x 13 grid, ranks 3 x 3, eight
// template landmarks) to a model file, so that the Python tests fit in a fraction of a second.
// Usage: mlw_python_test_model OUTPUT.mlw
#include "fitting/small_model.h"

#include <pcl/mlwave/io/model_io.h>

#include <exception>
#include <iostream>

int
main (int argc, char** argv)
{
  if (argc != 2) {
    std::cerr << "usage: mlw_python_test_model OUTPUT.mlw\n";
    return 1;
  }
  try {
    pcl::mlwave::saveModel (argv[1], *fitting_test::landmarkedModel ());
  }
  catch (const std::exception& error) {
    std::cerr << "mlw_python_test_model: " << error.what () << "\n";
    return 2;
  }
  return 0;
}
