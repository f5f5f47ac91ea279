#pragma once

#include <cstddef>

namespace pcl {
namespace mlwave {

/** \brief A read-only view of a run of vertex, edge or face indices owned by someone else.
  *
  * What SubdivisionLevel hands out for rings, incident faces and parents: no copy, valid as long
  * as the owner lives.
  */
class IndexSpan
{
public:
  IndexSpan () = default;
  IndexSpan (const int* begin, const int* end) : begin_ (begin), end_ (end) {}

  const int* begin () const { return begin_; }
  const int* end () const { return end_; }
  std::size_t size () const { return static_cast<std::size_t> (end_ - begin_); }
  bool empty () const { return begin_ == end_; }
  int operator[] (std::size_t i) const { return begin_[i]; }

  /** \brief True when \a index occurs in the span. */
  bool
  contains (int index) const
  {
    for (const int* it = begin_; it != end_; ++it)
      if (*it == index)
        return true;
    return false;
  }

private:
  const int* begin_ = nullptr;
  const int* end_ = nullptr;
};

} // namespace mlwave
} // namespace pcl
