#pragma once

#include <cstddef>
#include <initializer_list>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief A read-only view of one polygon's vertex indices. */
class PolygonView
{
public:
  PolygonView (const int* begin, const int* end) : begin_ (begin), end_ (end) {}

  const int* begin () const { return begin_; }
  const int* end () const { return end_; }
  std::size_t size () const { return static_cast<std::size_t> (end_ - begin_); }
  int operator[] (std::size_t i) const { return begin_[i]; }

private:
  const int* begin_;
  const int* end_;
};

/** \brief Polygons of any size (quads and triangles kept as they are), stored contiguously.
  *
  * Compressed-row layout: indices of polygon i are indices()[offsets()[i] .. offsets()[i+1]).
  * One allocation for the whole mesh instead of one per face.
  */
class PolygonList
{
public:
  PolygonList () : offsets_ {0} {}

  std::size_t size () const { return offsets_.size () - 1; }
  bool empty () const { return size () == 0; }

  void
  reserve (std::size_t polygons, std::size_t indices)
  {
    offsets_.reserve (polygons + 1);
    indices_.reserve (indices);
  }

  void
  clear ()
  {
    offsets_.assign (1, 0);
    indices_.clear ();
  }

  template <typename Iterator> void
  add (Iterator begin, Iterator end)
  {
    indices_.insert (indices_.end (), begin, end);
    offsets_.push_back (indices_.size ());
  }

  void add (std::initializer_list<int> polygon) { add (polygon.begin (), polygon.end ()); }

  PolygonView
  operator[] (std::size_t i) const
  {
    const int* base = indices_.data ();
    return {base + offsets_[i], base + offsets_[i + 1]};
  }

  /** \brief All indices of all polygons, back to back. */
  const std::vector<int>& indices () const { return indices_; }
  std::vector<int>& indices () { return indices_; }
  /** \brief size()+1 offsets into indices(); the first is 0. */
  const std::vector<std::size_t>& offsets () const { return offsets_; }

  /** \brief Size of the largest polygon (0 when empty). */
  std::size_t maxPolygonSize () const;

  bool operator== (const PolygonList& other) const
  {
    return offsets_ == other.offsets_ && indices_ == other.indices_;
  }
  bool operator!= (const PolygonList& other) const { return !(*this == other); }

private:
  std::vector<std::size_t> offsets_;
  std::vector<int> indices_;
};

} // namespace mlwave
} // namespace pcl
