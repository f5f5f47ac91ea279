#pragma once

#include <pcl/mlwave/common/landmark_set.h>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief What LandmarkMapping::apply does with a data-set landmark the table does not name. */
enum class UnmappedLandmarks
{
  Skip,   ///< leave it out (extra labels such as Bosphorus' ear lobes, BU rows without a template point)
  Reject  ///< throw InvalidInputError naming it
};

/** \brief A table from a data set's landmark names to template landmark names.
  *
  * Data sets name landmarks their own way (Bosphorus by label, BU-3DFE .bnd by row "0".."82"); the table,
  * read from a YAML file in launch_configs/landmarks/, translates them into the face template's names:
  *
  *     format: pcl_mlwave_landmark_mapping
  *     version: 1
  *     dataset: bosphorus
  *     landmarks:
  *       Nose tip: nose_tip
  *       Outer left eyebrow: eyebrow_left_outer
  *     unmapped: [Left ear lobe, Right ear lobe]
  *
  * Both sides are unique: one data-set name per template name and back. The optional \c unmapped list names
  * data-set landmarks the table knows and leaves out on purpose, so that a name it does not know at all (a
  * misspelled label) can be told from them (knows ()).
  */
class LandmarkMapping
{
public:
  using Entry = std::pair<std::string, std::string>;  ///< (data-set name, template name)

  LandmarkMapping () = default;
  explicit LandmarkMapping (std::string dataset) : dataset_ (std::move (dataset)) {}

  /** \brief Adds one pair; throws InvalidInputError for an empty name or a name that is already mapped. */
  void add (const std::string& dataset_name, const std::string& template_name);

  const std::string& dataset () const { return dataset_; }
  std::size_t size () const { return entries_.size (); }
  bool empty () const { return entries_.empty (); }
  /** \brief The pairs in file order. */
  const std::vector<Entry>& entries () const { return entries_; }

  /** \brief Declares \a dataset_name a landmark of the data set that maps to no template landmark; throws
    * InvalidInputError for an empty name or one that is already mapped or declared. */
  void addUnmapped (const std::string& dataset_name);
  /** \brief The data-set names left out on purpose, in file order. */
  const std::vector<std::string>& unmapped () const { return unmapped_; }
  /** \brief Whether \a dataset_name is mapped or declared unmapped (false: not a name of this data set). */
  bool knows (const std::string& dataset_name) const;

  /** \brief The template name for \a dataset_name, or nullptr when the table does not name it. */
  const std::string* templateName (const std::string& dataset_name) const;

  /** \brief Throws InvalidInputError listing every template name of the table missing from \a template_names
    * (e.g. FaceTemplate::landmarkNames ()). */
  void validateTemplateNames (const std::vector<std::string>& template_names) const;

  /** \brief \a dataset_landmarks renamed to template names, in the order of the input (unit kept). */
  LandmarkSet apply (const LandmarkSet& dataset_landmarks, UnmappedLandmarks unmapped = UnmappedLandmarks::Skip,
                     std::vector<std::string>* skipped = nullptr) const;

  bool operator== (const LandmarkMapping& other) const
  {
    return dataset_ == other.dataset_ && entries_ == other.entries_ && unmapped_ == other.unmapped_;
  }

private:
  std::string dataset_;
  std::vector<Entry> entries_;
  std::vector<std::string> unmapped_;
};

/** \brief Parses a landmark mapping table (YAML, layout above); throws FileError with the line for malformed
  * YAML, a missing or wrong format/version/dataset/landmarks key, an unmapped key that is not a list, non-scalar
  * names and duplicates (a name both mapped and unmapped included). */
LandmarkMapping
parseLandmarkMapping (std::string_view text, const std::string& source);

/** \brief Reads a landmark mapping table file. */
LandmarkMapping
loadLandmarkMapping (const std::string& path);

/** \brief Whether two landmark sets with shared names have the same handedness. */
enum class Handedness { Same, Mirrored, Undetermined };

/** \brief Compares the handedness of \a a and \a b over their common names: Mirrored when the best
  * orthogonal map between the centred sets is a reflection (a left/right mix-up in a mapping table), Undetermined
  * with fewer than 4 common landmarks or (nearly) coplanar ones. */
Handedness
compareHandedness (const LandmarkSet& a, const LandmarkSet& b);

} // namespace mlwave
} // namespace pcl
