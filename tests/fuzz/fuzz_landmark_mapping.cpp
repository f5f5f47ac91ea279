// libFuzzer target: the landmark mapping reader (yaml-cpp underneath) must reject bad input with
// FileError only; a table it accepts has unique, non-empty names on both sides.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/landmark_mapping.h>

#include <cstdint>
#include <cstdlib>
#include <set>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  using namespace pcl::mlwave;
  LandmarkMapping mapping;
  try {
    mapping = parseLandmarkMapping (std::string_view (reinterpret_cast<const char*> (data), size), "fuzz.yaml");
  }
  catch (const FileError&) {
    return 0;
  }
  std::set<std::string> sources, targets;
  for (const LandmarkMapping::Entry& entry : mapping.entries ())
    if (entry.first.empty () || entry.second.empty () || !sources.insert (entry.first).second ||
        !targets.insert (entry.second).second)
      std::abort ();
  for (const std::string& name : mapping.unmapped ())
    if (name.empty () || mapping.templateName (name) || !sources.insert (name).second || !mapping.knows (name))
      std::abort ();
  if (mapping.empty () || mapping.dataset ().empty ())
    std::abort ();
  return 0;
}
