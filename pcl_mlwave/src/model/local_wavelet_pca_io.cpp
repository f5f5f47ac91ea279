#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/hierarchy/grid_layout.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/local_wavelet_pca_io.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>

namespace pcl {
namespace mlwave {

LocalWaveletPcaContent
describeLocalWaveletPca (const LocalWaveletPca& model)
{
  LocalWaveletPcaContent content;
  content.face_template = model.getFaceTemplate ();
  const GridLayout& layout = model.getHierarchy ().gridLayout ();
  content.base_rows = layout.baseRows ();
  content.base_cols = layout.baseCols ();
  content.levels = layout.finestLevel ();
  content.basis = model.getBasis ();
  content.cubic_update_rings = model.getCubicUpdateRings ();
  content.num_identities = model.numTrainingIdentities ();
  content.expression_labels = model.expressionLabels ();
  for (int e = 0; e < model.numExpressions (); ++e)
    content.expressions.push_back (model.expression (e));
  content.unit = model.getUnit ();
  content.metadata = model.getMetadata ();
  return content;
}

LocalWaveletPca
assembleLocalWaveletPca (LocalWaveletPcaContent content)
{
  LocalWaveletPca model (SubdivisionHierarchyFactory::regularGrid (content.base_rows, content.base_cols, content.levels),
                         content.basis, content.cubic_update_rings,
                         std::make_shared<const FaceTemplate> (std::move (content.face_template)), content.num_identities,
                         std::move (content.expression_labels), std::move (content.expressions));
  model.setUnit (content.unit);
  model.setMetadata (std::move (content.metadata));
  return model;
}

std::string
formatLocalWaveletPca (const LocalWaveletPca& model)
{
  return formatLocalWaveletPcaContent (describeLocalWaveletPca (model));
}

LocalWaveletPca
parseLocalWaveletPca (std::string_view bytes, const std::string& source)
{
  LocalWaveletPcaContent content = parseLocalWaveletPcaContent (bytes, source);
  try {
    return assembleLocalWaveletPca (std::move (content));
  }
  catch (const InvalidInputError& error) {
    throw FileError (source, error.what ());  // unreachable after the content checks; kept to honour the contract
  }
}

LocalWaveletPca
loadLocalWaveletPca (const std::string& path)
{
  return parseLocalWaveletPca (readFileBytes (path), path);
}

void
saveLocalWaveletPca (const std::string& path, const LocalWaveletPca& model)
{
  const std::string bytes = formatLocalWaveletPca (model);
  writeFileAtomically (path, isGzipPath (path) ? gzipCompress (bytes) : bytes);
}

} // namespace mlwave
} // namespace pcl
