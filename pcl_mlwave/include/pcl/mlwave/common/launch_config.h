#pragma once

#include <pcl/mlwave/common/exceptions.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief A YAML launch configuration (the files under launch_configs/): typed look-ups of dotted keys ("fit.rho_s"),
  * with errors that name the file, the line and the key. Command-line flags override what it says.
  * Unknown keys are reported by unusedKeys() so that a misspelt parameter is not silently ignored. */
class LaunchConfig
{
public:
  LaunchConfig ();
  ~LaunchConfig ();
  LaunchConfig (LaunchConfig&&) noexcept;
  LaunchConfig& operator= (LaunchConfig&&) noexcept;

  /** \brief Reads \a path; throws FileError naming the file and line for YAML errors or a non-map root. */
  static LaunchConfig load (const std::string& path);
  static LaunchConfig parse (const std::string& yaml, const std::string& source);

  bool has (const std::string& key) const;
  std::optional<std::string> getString (const std::string& key) const;
  std::optional<double> getDouble (const std::string& key) const;
  std::optional<long long> getInteger (const std::string& key) const;
  std::optional<bool> getBool (const std::string& key) const;
  std::optional<std::vector<std::string>> getStringList (const std::string& key) const;

  /** \brief Sets \a field from \a key when the config has it (read as the field's type; an integer beyond int's range
    * is a FileError); returns whether it did. What a section's loader calls for each field it knows. */
  bool assign (const std::string& key, double& field) const;
  bool assign (const std::string& key, int& field) const;
  bool assign (const std::string& key, bool& field) const;
  /** \brief As above for a list of numbers (replacing \a field's entries): an item that is not a number of the
    * element type (a fraction in an int list, an int beyond int's range) is a FileError naming the key and the item. */
  bool assign (const std::string& key, std::vector<double>& field) const;
  bool assign (const std::string& key, std::vector<int>& field) const;

  /** \brief \a options after options.validate (), whose InvalidInputError becomes a FileError naming this config: the
    * last step of a section's loader. */
  template <class Options>
  const Options&
  validated (const Options& options) const
  {
    try {
      options.validate ();
    }
    catch (const InvalidInputError& error) {
      throw FileError (source (), error.what ());
    }
    return options;
  }

  /** \brief Scalar keys (dotted) that no get* call asked for. */
  std::vector<std::string> unusedKeys () const;
  /** \brief Throws FileError naming the file for the first key under \a section (e.g. "fit.") that no get* call
    * asked for: "unknown <what> '<key>'". A loader of a section calls it after reading every key it knows. */
  void rejectUnknownKeys (const std::string& section, const std::string& what) const;
  const std::string& source () const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace mlwave
} // namespace pcl
