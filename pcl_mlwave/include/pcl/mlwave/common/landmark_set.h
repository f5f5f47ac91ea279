#pragma once

#include <pcl/mlwave/common/units.h>

#include <Eigen/Core>

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief One named 3D landmark; vertex_index is the mesh vertex it sits on, or -1. */
struct Landmark
{
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero ();
  int vertex_index = -1;

  bool operator== (const Landmark& other) const
  {
    return name == other.name && position == other.position && vertex_index == other.vertex_index;
  }
};

/** \brief An ordered set of landmarks with unique names.
  *
  * Data sets key their landmarks differently: Bosphorus by label ("Nose tip"), BU by row
  * (".bnd" row 0..82, named "0".."82" here), plain text by either. Mapping tables translate
  * these names into template names; the set itself keeps the file's order and names.
  */
class LandmarkSet
{
public:
  using Ptr = std::shared_ptr<LandmarkSet>;
  using ConstPtr = std::shared_ptr<const LandmarkSet>;
  using const_iterator = std::vector<Landmark>::const_iterator;

  /** \brief Appends a landmark; throws InvalidInputError if the name is taken or empty. */
  void add (const std::string& name, const Eigen::Vector3d& position, int vertex_index = -1);
  void add (const Landmark& landmark) { add (landmark.name, landmark.position, landmark.vertex_index); }

  std::size_t size () const { return landmarks_.size (); }
  bool empty () const { return landmarks_.empty (); }
  const Landmark& operator[] (std::size_t i) const { return landmarks_[i]; }
  const_iterator begin () const { return landmarks_.begin (); }
  const_iterator end () const { return landmarks_.end (); }

  /** \brief The landmark called \a name, or nullptr. */
  const Landmark* find (const std::string& name) const;
  bool contains (const std::string& name) const { return find (name) != nullptr; }
  std::vector<std::string> names () const;

  LengthUnit getUnit () const { return unit_; }
  void setUnit (LengthUnit unit) { unit_ = unit; }
  /** \brief Rescales every position into \a target and retags the set. */
  void convertTo (LengthUnit target);

  /** \brief Same names, order, positions, vertex indices and unit. */
  bool operator== (const LandmarkSet& other) const
  {
    return unit_ == other.unit_ && landmarks_ == other.landmarks_;
  }
  bool operator!= (const LandmarkSet& other) const { return !(*this == other); }

private:
  std::vector<Landmark> landmarks_;
  std::unordered_map<std::string, std::size_t> index_by_name_;
  LengthUnit unit_ = LengthUnit::Millimetre;
};

} // namespace mlwave
} // namespace pcl
