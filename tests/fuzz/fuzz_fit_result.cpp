// libFuzzer target for the fit output files: parseFitWeights and parseSimilarity (the input is tried as
// both), parse or FileError; whatever parses must write and read back exactly equal.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/fit_result_io.h>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  const std::string_view text (reinterpret_cast<const char*> (data), size);
  try {
    const FitWeights weights = parseFitWeights (text, "fuzz.weights.txt");
    const FitWeights again = parseFitWeights (formatFitWeights (weights), "again.weights.txt");
    if (again.identity != weights.identity || again.expression != weights.expression)
      std::abort ();
  }
  catch (const FileError&) {
  }
  try {
    const SimilarityTransform similarity = parseSimilarity (text, "fuzz.transform.txt");
    const SimilarityTransform again = parseSimilarity (formatSimilarity (similarity), "again.transform.txt");
    if (again.scale != similarity.scale || again.rotation != similarity.rotation || again.translation != similarity.translation)
      std::abort ();
  }
  catch (const FileError&) {
  }
  return 0;
}
