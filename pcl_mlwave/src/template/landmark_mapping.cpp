// Landmark mapping tables; the one unit that includes yaml-cpp.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/template/landmark_mapping.h>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>

#include <algorithm>
#include <sstream>
#include <unordered_set>

namespace pcl {
namespace mlwave {

namespace {
constexpr const char* kFormat = "pcl_mlwave_landmark_mapping";
constexpr int kVersion = 1;
constexpr std::size_t kMaxTableBytes = 1 << 20;

/** Ignores every parse event: used to count a stream's documents. */
class IgnoreEvents : public YAML::EventHandler
{
public:
  void OnDocumentStart (const YAML::Mark&) override {}
  void OnDocumentEnd () override {}
  void OnNull (const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias (const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar (const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart (const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd () override {}
  void OnMapStart (const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd () override {}
};

/** 0, 1 or 2 (two or more) documents in \a text. Counted with a bound because yaml-cpp 0.7's own
  * document loop (YAML::LoadAll) never ends on some malformed streams, such as ",3}, &x". */
int
countDocuments (const std::string& text)
{
  std::istringstream stream (text);
  YAML::Parser parser (stream);
  IgnoreEvents ignore;
  int documents = 0;
  while (documents < 2 && parser.HandleNextDocument (ignore))
    ++documents;
  return documents;
}

/** 1-based line of \a node for errors. */
std::size_t
lineOf (const YAML::Node& node)
{
  const YAML::Mark mark = node.Mark ();
  return mark.line >= 0 ? static_cast<std::size_t> (mark.line) + 1 : 0;
}

[[noreturn]] void
failAt (const std::string& source, const YAML::Node& node, const std::string& message)
{
  const std::size_t line = lineOf (node);
  if (line == 0)
    throw FileError (source, message);
  throw FileError::atLine (source, line, message);
}

std::string
scalarOf (const YAML::Node& node, const std::string& source, const std::string& what)
{
  if (!node.IsScalar ())
    failAt (source, node, what + " must be a plain value");
  const std::string value = node.Scalar ();
  if (value.empty ())
    failAt (source, node, what + " must not be empty");
  return value;
}

LandmarkMapping
parseDocument (const YAML::Node& root, const std::string& source)
{
  if (!root.IsMap ())
    throw FileError (source, "a landmark mapping must be a YAML mapping with format, version, dataset and landmarks");
  auto require = [&] (const char* key) {
    const YAML::Node node = root[key];
    if (!node)
      failAt (source, root, std::string ("missing key '") + key + "'");
    return node;
  };
  const YAML::Node format = require ("format");
  if (scalarOf (format, source, "format") != kFormat)
    failAt (source, format, std::string ("format must be '") + kFormat + "'");
  const YAML::Node version = require ("version");
  const std::string version_text = scalarOf (version, source, "version");
  if (version_text != std::to_string (kVersion))
    failAt (source, version, "unsupported landmark mapping version '" + version_text + "' (this build reads " +
                                 std::to_string (kVersion) + ")");
  LandmarkMapping mapping (scalarOf (require ("dataset"), source, "dataset"));
  const YAML::Node landmarks = require ("landmarks");
  if (!landmarks.IsMap () || landmarks.size () == 0)
    failAt (source, landmarks, "landmarks must be a non-empty mapping from data-set names to template names");
  for (const auto& pair : landmarks) {
    const std::string dataset_name = scalarOf (pair.first, source, "a data-set landmark name");
    const std::string template_name = scalarOf (pair.second, source, "the template name of '" + dataset_name + "'");
    if (mapping.templateName (dataset_name))
      failAt (source, pair.first, "data-set landmark '" + dataset_name + "' is mapped twice");
    for (const LandmarkMapping::Entry& entry : mapping.entries ())
      if (entry.second == template_name)
        failAt (source, pair.second, "template landmark '" + template_name + "' is the target of both '" +
                                         entry.first + "' and '" + dataset_name + "'");
    mapping.add (dataset_name, template_name);
  }
  if (const YAML::Node unmapped = root["unmapped"]) {
    if (!unmapped.IsSequence ())
      failAt (source, unmapped, "unmapped must be a list of data-set landmark names");
    for (const YAML::Node& item : unmapped) {
      const std::string name = scalarOf (item, source, "an unmapped data-set landmark name");
      if (mapping.knows (name))
        failAt (source, item, "data-set landmark '" + name + "' is " +
                                  (mapping.templateName (name) ? "mapped and listed unmapped" : "listed unmapped twice"));
      mapping.addUnmapped (name);
    }
  }
  return mapping;
}
} // namespace

void
LandmarkMapping::add (const std::string& dataset_name, const std::string& template_name)
{
  if (dataset_name.empty () || template_name.empty ())
    throw InvalidInputError ("landmark mapping names must not be empty");
  if (std::find (unmapped_.begin (), unmapped_.end (), dataset_name) != unmapped_.end ())
    throw InvalidInputError ("data-set landmark '" + dataset_name + "' is already listed unmapped");
  for (const Entry& entry : entries_) {
    if (entry.first == dataset_name)
      throw InvalidInputError ("data-set landmark '" + dataset_name + "' is already mapped to '" + entry.second + "'");
    if (entry.second == template_name)
      throw InvalidInputError ("template landmark '" + template_name + "' is already the target of '" + entry.first + "'");
  }
  entries_.emplace_back (dataset_name, template_name);
}

void
LandmarkMapping::addUnmapped (const std::string& dataset_name)
{
  if (dataset_name.empty ())
    throw InvalidInputError ("landmark mapping names must not be empty");
  if (knows (dataset_name))
    throw InvalidInputError ("data-set landmark '" + dataset_name + "' is already in the table");
  unmapped_.push_back (dataset_name);
}

bool
LandmarkMapping::knows (const std::string& dataset_name) const
{
  return templateName (dataset_name) ||
         std::find (unmapped_.begin (), unmapped_.end (), dataset_name) != unmapped_.end ();
}

const std::string*
LandmarkMapping::templateName (const std::string& dataset_name) const
{
  for (const Entry& entry : entries_)
    if (entry.first == dataset_name)
      return &entry.second;
  return nullptr;
}

void
LandmarkMapping::validateTemplateNames (const std::vector<std::string>& template_names) const
{
  const std::unordered_set<std::string> known (template_names.begin (), template_names.end ());
  std::string unknown;
  for (const Entry& entry : entries_)
    if (!known.count (entry.second))
      unknown += (unknown.empty () ? "'" : ", '") + entry.second + "' (for '" + entry.first + "')";
  if (!unknown.empty ())
    throw InvalidInputError ("landmark mapping '" + dataset_ + "' names template landmarks the template lacks: " + unknown);
}

LandmarkSet
LandmarkMapping::apply (const LandmarkSet& dataset_landmarks, UnmappedLandmarks unmapped,
                        std::vector<std::string>* skipped) const
{
  LandmarkSet result;
  result.setUnit (dataset_landmarks.getUnit ());
  std::string rejected;
  for (const Landmark& landmark : dataset_landmarks) {
    const std::string* target = templateName (landmark.name);
    if (!target) {
      if (skipped)
        skipped->push_back (landmark.name);
      rejected += (rejected.empty () ? "'" : ", '") + landmark.name + "'";
      continue;
    }
    result.add (*target, landmark.position, landmark.vertex_index);
  }
  if (unmapped == UnmappedLandmarks::Reject && !rejected.empty ())
    throw InvalidInputError ("landmark mapping '" + dataset_ + "' does not know the landmarks " + rejected);
  return result;
}

LandmarkMapping
parseLandmarkMapping (std::string_view text, const std::string& source)
{
  if (text.size () > kMaxTableBytes)
    throw FileError (source, "too large for a landmark mapping table (" + std::to_string (text.size ()) + " bytes)");
  if (text.find ('\0') != std::string_view::npos)
    throw FileError (source, "binary data, not a YAML landmark mapping");
  try {
    const std::string copy (text);
    const int documents = countDocuments (copy);
    if (documents == 0)
      throw FileError (source, "empty: no YAML document, not a landmark mapping");
    if (documents > 1)
      throw FileError (source, "a landmark mapping file holds exactly one YAML document, not several");
    return parseDocument (YAML::Load (copy), source);
  }
  catch (const YAML::Exception& error) {
    const std::string message = error.msg.empty () ? std::string (error.what ()) : error.msg;
    if (error.mark.line >= 0)
      throw FileError::atLine (source, static_cast<std::size_t> (error.mark.line) + 1, "malformed YAML: " + message);
    throw FileError (source, "malformed YAML: " + message);
  }
  catch (const InvalidInputError& error) {
    throw FileError (source, error.what ());
  }
}

LandmarkMapping
loadLandmarkMapping (const std::string& path)
{
  return parseLandmarkMapping (readFileBytes (path), path);
}

Handedness
compareHandedness (const LandmarkSet& a, const LandmarkSet& b)
{
  std::vector<Eigen::Vector3d> pa, pb;
  for (const Landmark& landmark : a)
    if (const Landmark* other = b.find (landmark.name)) {
      pa.push_back (landmark.position);
      pb.push_back (other->position);
    }
  if (pa.size () < 4)
    return Handedness::Undetermined;
  Eigen::Vector3d ca = Eigen::Vector3d::Zero (), cb = Eigen::Vector3d::Zero ();
  for (std::size_t i = 0; i < pa.size (); ++i) {
    ca += pa[i];
    cb += pb[i];
  }
  ca /= static_cast<double> (pa.size ());
  cb /= static_cast<double> (pb.size ());
  Eigen::Matrix3d cross = Eigen::Matrix3d::Zero ();
  double spread_a = 0.0, spread_b = 0.0;
  for (std::size_t i = 0; i < pa.size (); ++i) {
    cross += (pa[i] - ca) * (pb[i] - cb).transpose ();
    spread_a += (pa[i] - ca).squaredNorm ();
    spread_b += (pb[i] - cb).squaredNorm ();
  }
  // det (cross) has the sign of the best orthogonal map's determinant; near zero it says nothing.
  const double determinant = cross.determinant ();
  const double scale = std::pow (spread_a * spread_b, 1.5);
  if (!(std::abs (determinant) > 1e-9 * scale))
    return Handedness::Undetermined;
  return determinant > 0.0 ? Handedness::Same : Handedness::Mirrored;
}

} // namespace mlwave
} // namespace pcl
