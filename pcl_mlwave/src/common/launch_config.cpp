#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/common/launch_config.h>

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace pcl {
namespace mlwave {

struct LaunchConfig::Impl
{
  std::string source;
  std::map<std::string, YAML::Node> scalars;  // dotted key -> node (scalars and sequences)
  mutable std::set<std::string> used;

  void
  collect (const YAML::Node& node, const std::string& prefix)
  {
    for (const auto& entry : node) {
      const std::string key = prefix.empty () ? entry.first.as<std::string> () : prefix + "." + entry.first.as<std::string> ();
      if (entry.second.IsMap ())
        collect (entry.second, key);
      else
        scalars[key] = entry.second;
    }
  }

  const YAML::Node*
  find (const std::string& key) const
  {
    const auto it = scalars.find (key);
    if (it == scalars.end ())
      return nullptr;
    used.insert (key);
    return &it->second;
  }

  template <typename T> std::optional<T>
  get (const std::string& key, const char* type) const
  {
    const YAML::Node* node = find (key);
    if (!node)
      return std::nullopt;
    try {
      return node->as<T> ();
    }
    catch (const YAML::Exception&) {
      throw FileError::atLine (source, static_cast<std::size_t> (node->Mark ().line + 1),
                               "'" + key + "' must be " + type);
    }
  }
};

LaunchConfig::LaunchConfig () : impl_ (std::make_unique<Impl> ()) {}
LaunchConfig::~LaunchConfig () = default;
LaunchConfig::LaunchConfig (LaunchConfig&&) noexcept = default;
LaunchConfig& LaunchConfig::operator= (LaunchConfig&&) noexcept = default;

LaunchConfig
LaunchConfig::load (const std::string& path)
{
  return parse (readFileBytes (path), path);
}

LaunchConfig
LaunchConfig::parse (const std::string& yaml, const std::string& source)
{
  LaunchConfig config;
  config.impl_->source = source;
  YAML::Node root;
  try {
    root = YAML::Load (yaml);
  }
  catch (const YAML::Exception& error) {
    throw FileError::atLine (source, static_cast<std::size_t> (error.mark.line + 1), error.msg);
  }
  if (root.IsNull ())
    return config;
  if (!root.IsMap ())
    throw FileError (source, "a launch configuration must be a YAML map of parameters");
  config.impl_->collect (root, "");
  return config;
}

bool LaunchConfig::has (const std::string& key) const { return impl_->scalars.count (key) > 0; }
const std::string& LaunchConfig::source () const { return impl_->source; }

std::optional<std::string>
LaunchConfig::getString (const std::string& key) const
{
  return impl_->get<std::string> (key, "a string");
}

std::optional<double>
LaunchConfig::getDouble (const std::string& key) const
{
  const std::optional<double> value = impl_->get<double> (key, "a number");
  if (value && !std::isfinite (*value))
    throw FileError::atLine (impl_->source, static_cast<std::size_t> (impl_->find (key)->Mark ().line + 1),
                             "'" + key + "' must be finite");
  return value;
}

std::optional<long long>
LaunchConfig::getInteger (const std::string& key) const
{
  return impl_->get<long long> (key, "an integer");
}

std::optional<bool>
LaunchConfig::getBool (const std::string& key) const
{
  return impl_->get<bool> (key, "true or false");
}

std::optional<std::vector<std::string>>
LaunchConfig::getStringList (const std::string& key) const
{
  return impl_->get<std::vector<std::string>> (key, "a list of strings");
}

std::vector<std::string>
LaunchConfig::unusedKeys () const
{
  std::vector<std::string> unused;
  for (const auto& entry : impl_->scalars)
    if (!impl_->used.count (entry.first))
      unused.push_back (entry.first);
  return unused;
}

bool
LaunchConfig::assign (const std::string& key, double& field) const
{
  const std::optional<double> value = getDouble (key);
  if (value)
    field = *value;
  return value.has_value ();
}

bool
LaunchConfig::assign (const std::string& key, int& field) const
{
  const std::optional<long long> value = getInteger (key);
  if (!value)
    return false;
  if (*value < std::numeric_limits<int>::min () || *value > std::numeric_limits<int>::max ())
    throw FileError (source (), "'" + key + "' is out of range");
  field = static_cast<int> (*value);
  return true;
}

bool
LaunchConfig::assign (const std::string& key, bool& field) const
{
  const std::optional<bool> value = getBool (key);
  if (value)
    field = *value;
  return value.has_value ();
}

namespace {

/** The items of a list key read as T (from_chars: the whole item, no sign prefix but '-', no overflow). */
template <class T>
bool
assignList (const LaunchConfig& config, const std::string& key, std::vector<T>& field, const char* what)
{
  const std::optional<std::vector<std::string>> items = config.getStringList (key);
  if (!items)
    return false;
  std::vector<T> values;
  for (const std::string& text : *items) {
    T value {};
    const auto [end, error] = std::from_chars (text.data (), text.data () + text.size (), value);
    if (error != std::errc () || end != text.data () + text.size ())
      throw FileError (config.source (), "'" + key + "' must be a list of " + what + ", not '" + text + "'");
    values.push_back (value);
  }
  field = std::move (values);
  return true;
}

} // namespace

bool
LaunchConfig::assign (const std::string& key, std::vector<double>& field) const
{
  return assignList (*this, key, field, "numbers");
}

bool
LaunchConfig::assign (const std::string& key, std::vector<int>& field) const
{
  return assignList (*this, key, field, "whole numbers");
}

void
LaunchConfig::rejectUnknownKeys (const std::string& section, const std::string& what) const
{
  // "fit." also catches a scalar "fit: 3", which would otherwise hide the whole section.
  const std::string bare = !section.empty () && section.back () == '.' ? section.substr (0, section.size () - 1) : section;
  for (const std::string& key : unusedKeys ())
    if (key.rfind (section, 0) == 0 || key == bare)
      throw FileError (source (), "unknown " + what + " '" + key + "'");
}

} // namespace mlwave
} // namespace pcl
