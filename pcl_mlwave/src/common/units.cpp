#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/common/units.h>

namespace pcl {
namespace mlwave {

double
millimetresPer (LengthUnit unit)
{
  switch (unit) {
    case LengthUnit::Millimetre: return 1.0;
    case LengthUnit::Centimetre: return 10.0;
    case LengthUnit::Metre: return 1000.0;
  }
  throw InvalidInputError ("unknown length unit");
}

double
conversionFactor (LengthUnit from, LengthUnit to)
{
  return millimetresPer (from) / millimetresPer (to);
}

std::string
toString (LengthUnit unit)
{
  switch (unit) {
    case LengthUnit::Millimetre: return "mm";
    case LengthUnit::Centimetre: return "cm";
    case LengthUnit::Metre: return "m";
  }
  throw InvalidInputError ("unknown length unit");
}

LengthUnit
parseLengthUnit (std::string_view text)
{
  if (text == "mm" || text == "millimetre" || text == "millimetres" || text == "millimeter" || text == "millimeters")
    return LengthUnit::Millimetre;
  if (text == "cm" || text == "centimetre" || text == "centimetres" || text == "centimeter" || text == "centimeters")
    return LengthUnit::Centimetre;
  if (text == "m" || text == "metre" || text == "metres" || text == "meter" || text == "meters")
    return LengthUnit::Metre;
  throw InvalidInputError ("unknown length unit '" + std::string (text) + "' (expected mm, cm or m)");
}

} // namespace mlwave
} // namespace pcl
