#pragma once

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief The length unit that a mesh, cloud or landmark set is expressed in.
  *
  * The library works in millimetres; inputs carry a tag so that conversion happens once, at the edge.
  */
enum class LengthUnit { Millimetre, Centimetre, Metre };

/** \brief How many millimetres one \a unit is. */
double
millimetresPer (LengthUnit unit);

/** \brief The factor that converts a length in \a from into a length in \a to. */
double
conversionFactor (LengthUnit from, LengthUnit to);

/** \brief "mm", "cm" or "m". */
std::string
toString (LengthUnit unit);

/** \brief Parses "mm", "cm" or "m" (also "millimetre(s)", ...); throws InvalidInputError otherwise. */
LengthUnit
parseLengthUnit (std::string_view text);

} // namespace mlwave
} // namespace pcl
