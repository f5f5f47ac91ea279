#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/ply_io.h>

#include "io/byte_reader.h"
#include "io/number_format.h"
#include "io/number_parse.h"
#include "io/text_scanner.h"
#include "io/writer_support.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_set>
#include <vector>

namespace pcl {
namespace mlwave {

using io_detail::ByteReader;
using io_detail::Endian;
using io_detail::LineTokens;
using io_detail::TextScanner;

namespace {

enum class PlyType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct PlyTypeName
{
  std::string_view name;
  PlyType type;
};

constexpr PlyTypeName kPlyTypeNames[] = {
  {"char", PlyType::Int8},     {"int8", PlyType::Int8},     {"uchar", PlyType::UInt8},    {"uint8", PlyType::UInt8},
  {"short", PlyType::Int16},   {"int16", PlyType::Int16},   {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},
  {"int", PlyType::Int32},     {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},    {"uint32", PlyType::UInt32},
  {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64}, {"float64", PlyType::Float64},
};

bool
lookUpType (std::string_view name, PlyType& type)
{
  for (const PlyTypeName& entry : kPlyTypeNames)
    if (entry.name == name) {
      type = entry.type;
      return true;
    }
  return false;
}

std::size_t
typeSize (PlyType type)
{
  switch (type) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 8;
}

bool
isIntegral (PlyType type)
{
  return type != PlyType::Float32 && type != PlyType::Float64;
}

const char*
typeName (PlyType type)
{
  switch (type) {
    case PlyType::Int8: return "char";
    case PlyType::UInt8: return "uchar";
    case PlyType::Int16: return "short";
    case PlyType::UInt16: return "ushort";
    case PlyType::Int32: return "int";
    case PlyType::UInt32: return "uint";
    case PlyType::Float32: return "float";
    case PlyType::Float64: return "double";
  }
  return "?";
}

/** Range of an integral type, for ASCII values that must fit the declared type. */
void
integerRange (PlyType type, long long& lo, long long& hi)
{
  switch (type) {
    case PlyType::Int8: lo = -128; hi = 127; return;
    case PlyType::UInt8: lo = 0; hi = 255; return;
    case PlyType::Int16: lo = -32768; hi = 32767; return;
    case PlyType::UInt16: lo = 0; hi = 65535; return;
    case PlyType::Int32: lo = std::numeric_limits<std::int32_t>::min (); hi = std::numeric_limits<std::int32_t>::max (); return;
    default: lo = 0; hi = std::numeric_limits<std::uint32_t>::max (); return;
  }
}

/** What a property means to the mesh; Skip for everything the mesh has no place for. */
enum class Role : std::uint8_t { Skip, X, Y, Z, NormalX, NormalY, NormalZ, TexU, TexV, Mask, FaceIndices };

struct PlyProperty
{
  std::string name;
  std::size_t line = 0;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
  PlyType value_type = PlyType::Float32;
  Role role = Role::Skip;
};

struct PlyElement
{
  std::string name;
  unsigned long long count = 0;
  std::size_t line = 0;
  std::vector<PlyProperty> properties;
  bool is_vertex = false;
  bool is_face = false;

  PlyProperty*
  find (std::string_view property_name)
  {
    for (PlyProperty& property : properties)
      if (property.name == property_name)
        return &property;
    return nullptr;
  }
};

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyHeader
{
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;
  unsigned long long vertex_count = 0;
  bool has_normals = false;
  bool has_texcoords = false;
  bool has_mask = false;
};

/** The role of a scalar vertex property \a name, if it is present as a scalar. */
bool
assignScalar (PlyElement& element, std::string_view name, Role role)
{
  PlyProperty* property = element.find (name);
  if (!property || property->is_list)
    return false;
  property->role = role;
  return true;
}

void
assignVertexRoles (PlyElement& vertex, PlyHeader& header, const std::string& source)
{
  const std::pair<const char*, Role> axes[] = {{"x", Role::X}, {"y", Role::Y}, {"z", Role::Z}};
  for (const auto& [name, role] : axes) {
    const PlyProperty* property = vertex.find (name);
    if (!property)
      throw FileError::atLine (source, vertex.line, std::string ("element vertex has no property '") + name + "'");
    if (property->is_list)
      throw FileError::atLine (source, property->line, std::string ("vertex property '") + name + "' must be a scalar");
    assignScalar (vertex, name, role);
  }
  const auto scalarPresent = [&vertex] (const char* name) {
    const PlyProperty* property = vertex.find (name);
    return property && !property->is_list;
  };
  if (scalarPresent ("nx") && scalarPresent ("ny") && scalarPresent ("nz")) {
    assignScalar (vertex, "nx", Role::NormalX);
    assignScalar (vertex, "ny", Role::NormalY);
    assignScalar (vertex, "nz", Role::NormalZ);
    header.has_normals = true;
  }
  const std::pair<const char*, const char*> texcoord_names[] = {{"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}};
  for (const auto& [u, v] : texcoord_names)
    if (scalarPresent (u) && scalarPresent (v)) {
      assignScalar (vertex, u, Role::TexU);
      assignScalar (vertex, v, Role::TexV);
      header.has_texcoords = true;
      break;
    }
  if (PlyProperty* mask = vertex.find ("mask")) {
    if (mask->is_list || !isIntegral (mask->value_type))
      throw FileError::atLine (source, mask->line, "vertex property 'mask' must be an integer scalar");
    mask->role = Role::Mask;
    header.has_mask = true;
  }
}

void
assignFaceRoles (PlyElement& face, const std::string& source)
{
  for (PlyProperty& property : face.properties)
    if (property.name == "vertex_indices" || property.name == "vertex_index") {
      if (!property.is_list || !isIntegral (property.value_type))
        throw FileError::atLine (source, property.line, "face property '" + property.name + "' must be a list of integers");
      property.role = Role::FaceIndices;
      return;
    }
  throw FileError::atLine (source, face.line, "element face has no list property 'vertex_indices'");
}

PlyType
parseTypeToken (std::string_view token, const TextScanner& scanner)
{
  PlyType type;
  if (!lookUpType (token, type))
    scanner.fail ("unknown property type '" + std::string (token.substr (0, 40)) + "'");
  return type;
}

PlyHeader
parseHeader (std::string_view bytes, TextScanner& scanner)
{
  const std::string& source = scanner.source ();
  io_detail::rejectEmptyText (bytes, source);
  if (io_detail::trim (bytes.substr (0, bytes.find ('\n'))) != "ply")
    throw FileError::atLine (source, 1, "missing 'ply' magic");
  std::string_view line;
  scanner.nextLine (line);

  PlyHeader header;
  bool have_format = false, seen_vertex = false, seen_face = false;
  std::unordered_set<std::string> property_names;  // of the current element
  while (true) {
    // Without end_header a binary file would run into its data; say what is wrong instead.
    const std::string_view rest = scanner.remainder ();
    if (rest.empty ())
      scanner.fail ("missing end_header");
    if (rest.substr (0, rest.find ('\n')).find ('\0') != std::string_view::npos)
      throw FileError::atLine (source, scanner.lineNumber () + 1, "missing end_header (binary data in the header)");
    scanner.nextLine (line);
    LineTokens tokens (line, scanner);
    std::string_view keyword;
    if (!tokens.next (keyword))
      continue;
    if (keyword == "end_header")
      break;
    if (keyword == "comment" || keyword == "obj_info")
      continue;
    if (keyword == "format") {
      if (have_format)
        scanner.fail ("second format line");
      const std::string_view name = tokens.require ("format name");
      if (name == "ascii")
        header.format = PlyFormat::Ascii;
      else if (name == "binary_little_endian")
        header.format = PlyFormat::BinaryLittleEndian;
      else if (name == "binary_big_endian")
        header.format = PlyFormat::BinaryBigEndian;
      else
        scanner.fail ("unknown PLY format '" + std::string (name.substr (0, 40)) + "'");
      const std::string_view version = tokens.require ("format version");
      if (version != "1.0" && version != "1")
        scanner.fail ("unsupported PLY version '" + std::string (version.substr (0, 40)) + "'");
      have_format = true;
    }
    else if (keyword == "element") {
      PlyElement element;
      element.name = std::string (tokens.require ("element name"));
      element.count = static_cast<unsigned long long> (
        tokens.nextInteger ("element count", 0, std::numeric_limits<long long>::max ()));
      element.line = scanner.lineNumber ();
      element.is_vertex = element.name == "vertex";
      element.is_face = element.name == "face";
      // Flags and a name set rather than searches, so that a header of many thousand elements or
      // properties is not quadratic.
      if ((element.is_vertex && seen_vertex) || (element.is_face && seen_face))
        scanner.fail ("second element '" + element.name + "'");
      seen_vertex = seen_vertex || element.is_vertex;
      seen_face = seen_face || element.is_face;
      property_names.clear ();
      if (element.is_vertex) {
        // Face indices are ints, so more vertices could not be referenced.
        if (element.count > static_cast<unsigned long long> (std::numeric_limits<int>::max ()))
          scanner.fail ("vertex count " + std::to_string (element.count) + " exceeds the int index range");
        header.vertex_count = element.count;
      }
      header.elements.push_back (std::move (element));
    }
    else if (keyword == "property") {
      if (header.elements.empty ())
        scanner.fail ("property before any element");
      PlyProperty property;
      property.line = scanner.lineNumber ();
      const std::string_view type = tokens.require ("property type");
      if (type == "list") {
        property.is_list = true;
        property.count_type = parseTypeToken (tokens.require ("list count type"), scanner);
        if (!isIntegral (property.count_type))
          scanner.fail (std::string ("list count type must be an integer type, not ") + typeName (property.count_type));
        property.value_type = parseTypeToken (tokens.require ("list item type"), scanner);
      }
      else
        property.value_type = parseTypeToken (type, scanner);
      property.name = std::string (tokens.require ("property name"));
      PlyElement& element = header.elements.back ();
      if (!property_names.insert (property.name).second)
        scanner.fail ("second property '" + property.name + "' in element '" + element.name + "'");
      element.properties.push_back (std::move (property));
    }
    else
      scanner.fail ("unknown header keyword '" + std::string (keyword.substr (0, 40)) + "'");
    if (!tokens.atEnd ())
      scanner.fail ("unexpected '" + std::string (tokens.rest ().substr (0, 40)) + "' at the end of a header line");
  }
  if (!have_format)
    scanner.fail ("no format line before end_header");
  header.data_offset = std::min (scanner.position (), bytes.size ());
  for (PlyElement& element : header.elements) {
    if (element.is_vertex)
      assignVertexRoles (element, header, source);
    else if (element.is_face)
      assignFaceRoles (element, source);
  }
  return header;
}

/** "element 'vertex' after 2 of 3 records", for truncation messages. */
std::string
progress (const PlyElement& element, unsigned long long record)
{
  return "element '" + element.name + "' after " + std::to_string (record) + " of " + std::to_string (element.count) +
         " records";
}

/** Values of binary data, read with bounds checks; errors name the byte offset of the value. */
class BinaryValues
{
public:
  BinaryValues (std::string_view bytes, const std::string& source, std::size_t offset, Endian endian)
  : reader_ (bytes, source), endian_ (endian)
  {
    reader_.seek (offset);
    start_ = offset;
  }

  void
  enterRecord (const PlyElement& element, unsigned long long record)
  {
    element_ = &element;
    record_ = record;
  }

  /** False when records of \a element hold no data; fails when its count cannot fit the bytes left. */
  bool
  checkCount (const PlyElement& element)
  {
    std::size_t minimum = 0;
    for (const PlyProperty& property : element.properties) {
      minimum += typeSize (property.is_list ? property.count_type : property.value_type);
      if (property.role == Role::FaceIndices)
        minimum += 3 * typeSize (property.value_type);
    }
    if (minimum == 0 || element.count == 0)
      return false;
    if (element.count > reader_.remaining () / minimum)
      reader_.fail ("element '" + element.name + "' declares " + std::to_string (element.count) +
                    " records of at least " + std::to_string (minimum) + " bytes, but only " +
                    std::to_string (reader_.remaining ()) + " bytes remain");
    return true;
  }

  double
  read (PlyType type)
  {
    start_ = reader_.offset ();
    if (reader_.remaining () < typeSize (type))
      fail ("truncated: data ends in " + progress (*element_, record_));
    static const std::string kWhat = "property value";
    switch (type) {
      case PlyType::Int8: return reader_.read<std::int8_t> (kWhat, endian_);
      case PlyType::UInt8: return reader_.read<std::uint8_t> (kWhat, endian_);
      case PlyType::Int16: return reader_.read<std::int16_t> (kWhat, endian_);
      case PlyType::UInt16: return reader_.read<std::uint16_t> (kWhat, endian_);
      case PlyType::Int32: return reader_.read<std::int32_t> (kWhat, endian_);
      case PlyType::UInt32: return reader_.read<std::uint32_t> (kWhat, endian_);
      case PlyType::Float32: return reader_.read<float> (kWhat, endian_);
      case PlyType::Float64: return reader_.read<double> (kWhat, endian_);
    }
    return 0.0;
  }

  /** Fails unless \a count values of \a type are there; checked before reading a list into memory. */
  void
  requireValues (PlyType type, unsigned long long count)
  {
    if (count > reader_.remaining () / typeSize (type))
      fail ("truncated: list of " + std::to_string (count) + " values runs past the end of the file in " +
            progress (*element_, record_));
  }

  void
  skip (PlyType type, unsigned long long count)
  {
    requireValues (type, count);
    reader_.seek (reader_.offset () + static_cast<std::size_t> (count) * typeSize (type));
  }

  /** Trailing whitespace (a final newline some writers add) is accepted; other bytes are not. */
  void
  finish ()
  {
    const std::string_view rest = reader_.readBytes (reader_.remaining (), "trailing data");
    for (std::size_t i = 0; i < rest.size (); ++i)
      if (!io_detail::isSpace (rest[i]))
        reader_.failAt (reader_.size () - rest.size () + i,
                        std::to_string (rest.size () - i) + " bytes of unexpected data after the last element");
  }

  [[noreturn]] void fail (const std::string& message) const { reader_.failAt (start_, message); }

private:
  ByteReader reader_;
  Endian endian_;
  std::size_t start_ = 0;  // offset of the value being read, where errors point
  const PlyElement* element_ = nullptr;
  unsigned long long record_ = 0;
};

/** Values of ASCII data as a stream of whitespace-separated tokens; errors name the line. */
class AsciiValues
{
public:
  explicit AsciiValues (TextScanner& scanner) : scanner_ (scanner) {}

  void
  enterRecord (const PlyElement& element, unsigned long long record)
  {
    element_ = &element;
    record_ = record;
  }

  /** A record needs one token per value, and every token but the last a separator after it. */
  bool
  checkCount (const PlyElement& element)
  {
    unsigned long long tokens = 0;
    for (const PlyProperty& property : element.properties)
      tokens += property.role == Role::FaceIndices ? 4 : 1;
    if (tokens == 0 || element.count == 0)
      return false;
    const unsigned long long available = rest_.size () + scanner_.remainder ().size ();
    const unsigned long long most = (available + 1) / (2 * tokens);
    if (element.count > most)
      throw FileError::atLine (scanner_.source (), element.line,
                               "element '" + element.name + "' declares " + std::to_string (element.count) +
                                 " records, but the " + std::to_string (available) + " bytes of data hold at most " +
                                 std::to_string (most));
    return true;
  }

  double
  read (PlyType type)
  {
    std::string_view token;
    if (!nextToken (token))
      fail ("truncated: data ends in " + progress (*element_, record_));
    if (isIntegral (type)) {
      long long value = 0, lo = 0, hi = 0;
      if (!io_detail::parseIntegerToken (token, value))
        fail (std::string ("expected an integer (") + typeName (type) + "), got '" + std::string (token.substr (0, 40)) + "'");
      integerRange (type, lo, hi);
      if (value < lo || value > hi)
        fail ("value " + std::to_string (value) + " out of range for " + typeName (type));
      return static_cast<double> (value);
    }
    double value = 0.0;
    if (!io_detail::parseDoubleToken (token, value))
      fail (std::string ("expected a number (") + typeName (type) + "), got '" + std::string (token.substr (0, 40)) + "'");
    return value;
  }

  void requireValues (PlyType, unsigned long long) {}

  void
  skip (PlyType type, unsigned long long count)
  {
    for (unsigned long long i = 0; i < count; ++i)  // each value consumes a token, so this ends with the data
      read (type);
  }

  void
  finish ()
  {
    std::string_view token;
    if (nextToken (token))
      fail ("unexpected '" + std::string (token.substr (0, 40)) + "' after the last element");
  }

  [[noreturn]] void fail (const std::string& message) const { scanner_.fail (message); }

private:
  bool
  nextToken (std::string_view& token)
  {
    while (!io_detail::nextToken (rest_, token))
      if (!scanner_.nextLine (rest_))
        return false;
    return true;
  }

  TextScanner& scanner_;
  std::string_view rest_;  // unread part of the current line
  const PlyElement* element_ = nullptr;
  unsigned long long record_ = 0;
};

const char*
roleName (Role role)
{
  switch (role) {
    case Role::X: return "x";
    case Role::Y: return "y";
    case Role::Z: return "z";
    case Role::NormalX: return "nx";
    case Role::NormalY: return "ny";
    case Role::NormalZ: return "nz";
    case Role::TexU: return "texture u";
    case Role::TexV: return "texture v";
    default: return "value";
  }
}

template <typename Values> Mesh
readBody (const PlyHeader& header, Values& values)
{
  Mesh mesh;
  const Eigen::Index vertex_count = static_cast<Eigen::Index> (header.vertex_count);
  std::vector<int> polygon;
  for (const PlyElement& element : header.elements) {
    if (!values.checkCount (element))
      continue;
    if (element.is_vertex) {
      mesh.vertices.resize (3, vertex_count);
      if (header.has_normals)
        mesh.normals.resize (3, vertex_count);
      if (header.has_texcoords)
        mesh.texcoords.resize (2, vertex_count);
      if (header.has_mask)
        mesh.mask.resize (header.vertex_count);
    }
    else if (element.is_face)
      mesh.faces.reserve (element.count, element.count * 3);
    for (unsigned long long record = 0; record < element.count; ++record) {
      values.enterRecord (element, record);
      const Eigen::Index v = static_cast<Eigen::Index> (record);
      for (const PlyProperty& property : element.properties) {
        if (!property.is_list) {
          const double value = values.read (property.value_type);
          if (property.role == Role::Skip)
            continue;
          if (property.role == Role::Mask) {
            if (value < 0 || value > 255)
              values.fail ("vertex " + std::to_string (record) + ": mask value " + std::to_string (value) +
                           " out of range [0, 255]");
            mesh.mask[static_cast<std::size_t> (record)] = static_cast<std::uint8_t> (value);
            continue;
          }
          if (!std::isfinite (value))
            values.fail ("vertex " + std::to_string (record) + ": " + roleName (property.role) + " is not finite");
          switch (property.role) {
            case Role::X: mesh.vertices (0, v) = value; break;
            case Role::Y: mesh.vertices (1, v) = value; break;
            case Role::Z: mesh.vertices (2, v) = value; break;
            case Role::NormalX: mesh.normals (0, v) = value; break;
            case Role::NormalY: mesh.normals (1, v) = value; break;
            case Role::NormalZ: mesh.normals (2, v) = value; break;
            case Role::TexU: mesh.texcoords (0, v) = value; break;
            case Role::TexV: mesh.texcoords (1, v) = value; break;
            default: break;
          }
          continue;
        }
        const double count_value = values.read (property.count_type);
        if (count_value < 0)
          values.fail ("negative list length " + std::to_string (static_cast<long long> (count_value)));
        const unsigned long long count = static_cast<unsigned long long> (count_value);
        if (property.role != Role::FaceIndices) {
          values.skip (property.value_type, count);
          continue;
        }
        if (count < 3)
          values.fail ("face " + std::to_string (record) + " has " + std::to_string (count) +
                       " vertices (at least 3 needed)");
        values.requireValues (property.value_type, count);
        polygon.clear ();
        for (unsigned long long k = 0; k < count; ++k) {
          const double index = values.read (property.value_type);
          if (index < 0 || index >= static_cast<double> (vertex_count))
            values.fail ("face " + std::to_string (record) + ": vertex index " +
                         std::to_string (static_cast<long long> (index)) + " out of range [0, " +
                         std::to_string (vertex_count) + ")");
          polygon.push_back (static_cast<int> (index));
        }
        mesh.faces.add (polygon.begin (), polygon.end ());
      }
    }
  }
  values.finish ();
  if (header.has_texcoords && !mesh.faces.empty ())
    mesh.texcoord_faces = mesh.faces;
  return mesh;
}

/** Texture coordinates one per vertex, when the mesh's per-corner ones amount to that. */
bool
perVertexTexcoords (const Mesh& mesh, Eigen::Matrix2Xd& per_vertex)
{
  const Eigen::Index n = mesh.numVertices ();
  if (!mesh.hasTexcoords () || n == 0)
    return false;
  if (mesh.texcoord_faces == mesh.faces && mesh.texcoords.cols () == n) {
    per_vertex = mesh.texcoords;
    return true;
  }
  if (mesh.faces.empty () || mesh.texcoord_faces.size () != mesh.faces.size ())
    return false;
  std::vector<int> chosen (static_cast<std::size_t> (n), -1);
  const std::vector<int>& corners = mesh.faces.indices ();
  const std::vector<int>& texture_corners = mesh.texcoord_faces.indices ();
  for (std::size_t c = 0; c < corners.size (); ++c) {
    int& assigned = chosen[static_cast<std::size_t> (corners[c])];
    const int named = texture_corners[c];
    if (assigned >= 0 && assigned != named && mesh.texcoords.col (assigned) != mesh.texcoords.col (named))
      return false;  // a seam: this vertex has two texture coordinates
    assigned = named;
  }
  per_vertex.resize (2, n);
  for (Eigen::Index v = 0; v < n; ++v) {
    const int assigned = chosen[static_cast<std::size_t> (v)];
    if (assigned < 0)
      return false;  // a vertex no face uses has no texture coordinate
    per_vertex.col (v) = mesh.texcoords.col (assigned);
  }
  return true;
}

} // namespace

Mesh
parsePly (std::string_view bytes, const std::string& source)
{
  TextScanner scanner (bytes, source);
  const PlyHeader header = parseHeader (bytes, scanner);
  if (header.format == PlyFormat::Ascii) {
    AsciiValues values (scanner);
    return readBody (header, values);
  }
  BinaryValues values (bytes, source, header.data_offset,
                       header.format == PlyFormat::BinaryBigEndian ? Endian::Big : Endian::Little);
  return readBody (header, values);
}

Mesh
loadPly (const std::string& path)
{
  return parsePly (readFileBytes (path), path);
}

std::string
formatPly (const Mesh& mesh, PlyEncoding encoding)
{
  return formatPly (mesh, encoding, PlyVertexAttributes ());
}

std::string
formatPly (const Mesh& mesh, PlyEncoding encoding, const PlyVertexAttributes& attributes)
{
  io_detail::validateForOutput (mesh, "PLY output", true);
  {
    std::unordered_set<std::string> names {"x", "y", "z", "nx", "ny", "nz", "s", "t", "mask", "red", "green", "blue"};
    for (const PlyVertexAttributes::Scalar& scalar : attributes.scalars) {
      const bool identifier = !scalar.name.empty () && std::all_of (scalar.name.begin (), scalar.name.end (), [] (char c) {
        return std::isalnum (static_cast<unsigned char> (c)) || c == '_';
      });
      if (!identifier)
        throw InvalidInputError ("PLY output: vertex attribute name '" + scalar.name + "' is not a plain identifier");
      if (!names.insert (scalar.name).second)
        throw InvalidInputError ("PLY output: vertex attribute '" + scalar.name + "' is written twice");
      if (static_cast<Eigen::Index> (scalar.values.size ()) != mesh.numVertices ())
        throw InvalidInputError ("PLY output: vertex attribute '" + scalar.name + "' has " +
                                 std::to_string (scalar.values.size ()) + " values for " +
                                 std::to_string (mesh.numVertices ()) + " vertices");
    }
    if (!attributes.colours.empty () && static_cast<Eigen::Index> (attributes.colours.size ()) != mesh.numVertices ())
      throw InvalidInputError ("PLY output: " + std::to_string (attributes.colours.size ()) + " vertex colours for " +
                               std::to_string (mesh.numVertices ()) + " vertices");
  }
  const bool with_colours = !attributes.colours.empty ();
  Eigen::Matrix2Xd texcoords;
  const bool textured = perVertexTexcoords (mesh, texcoords);
  const bool with_normals = mesh.hasNormals ();
  const bool with_mask = mesh.hasMask ();
  const bool ascii = encoding == PlyEncoding::Ascii;
  const bool long_polygons = mesh.faces.maxPolygonSize () > 255;
  const Eigen::Index n = mesh.numVertices ();

  std::string out;
  out.reserve (256 + static_cast<std::size_t> (n) * (ascii ? 80 : 65) + mesh.faces.indices ().size () * (ascii ? 8 : 4) +
               mesh.faces.size () * 4);
  out += "ply\nformat ";
  out += ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  out += "comment written by pcl_mlwave\n";
  out += "element vertex " + std::to_string (n) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  if (with_normals)
    out += "property double nx\nproperty double ny\nproperty double nz\n";
  if (textured)
    out += "property double s\nproperty double t\n";
  if (with_mask)
    out += "property uchar mask\n";
  for (const PlyVertexAttributes::Scalar& scalar : attributes.scalars)
    out += "property float " + scalar.name + "\n";
  if (with_colours)
    out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (!mesh.faces.empty ()) {
    out += "element face " + std::to_string (mesh.faces.size ()) + "\n";
    out += long_polygons ? "property list uint int vertex_indices\n" : "property list uchar int vertex_indices\n";
  }
  out += "end_header\n";

  if (ascii) {
    for (Eigen::Index v = 0; v < n; ++v) {
      io_detail::appendNumbers (out, mesh.vertices.col (v));
      if (with_normals) {
        out += ' ';
        io_detail::appendNumbers (out, mesh.normals.col (v));
      }
      if (textured) {
        out += ' ';
        io_detail::appendNumbers (out, texcoords.col (v));
      }
      if (with_mask) {
        out += ' ';
        io_detail::appendNumber (out, static_cast<int> (mesh.mask[static_cast<std::size_t> (v)]));
      }
      for (const PlyVertexAttributes::Scalar& scalar : attributes.scalars) {
        const float value = scalar.values[static_cast<std::size_t> (v)];
        out += ' ';
        if (std::isnan (value))
          out += "nan";
        else {
          char buffer[24];  // shortest text that reads back as the same float
          out.append (buffer, std::to_chars (buffer, buffer + sizeof (buffer), value).ptr);
        }
      }
      if (with_colours)
        for (std::uint8_t channel : attributes.colours[static_cast<std::size_t> (v)]) {
          out += ' ';
          io_detail::appendNumber (out, static_cast<int> (channel));
        }
      out += '\n';
    }
    for (std::size_t f = 0; f < mesh.faces.size (); ++f) {
      const PolygonView polygon = mesh.faces[f];
      io_detail::appendNumber (out, static_cast<long long> (polygon.size ()));
      for (int index : polygon) {
        out += ' ';
        io_detail::appendNumber (out, index);
      }
      out += '\n';
    }
    return out;
  }

  using io_detail::appendLittleEndian;
  for (Eigen::Index v = 0; v < n; ++v) {
    for (int axis = 0; axis < 3; ++axis)
      appendLittleEndian (out, mesh.vertices (axis, v));
    if (with_normals)
      for (int axis = 0; axis < 3; ++axis)
        appendLittleEndian (out, mesh.normals (axis, v));
    if (textured)
      for (int axis = 0; axis < 2; ++axis)
        appendLittleEndian (out, texcoords (axis, v));
    if (with_mask)
      appendLittleEndian (out, mesh.mask[static_cast<std::size_t> (v)]);
    for (const PlyVertexAttributes::Scalar& scalar : attributes.scalars)
      appendLittleEndian (out, scalar.values[static_cast<std::size_t> (v)]);
    if (with_colours)
      for (std::uint8_t channel : attributes.colours[static_cast<std::size_t> (v)])
        appendLittleEndian (out, channel);
  }
  for (std::size_t f = 0; f < mesh.faces.size (); ++f) {
    const PolygonView polygon = mesh.faces[f];
    if (long_polygons)
      appendLittleEndian (out, static_cast<std::uint32_t> (polygon.size ()));
    else
      appendLittleEndian (out, static_cast<std::uint8_t> (polygon.size ()));
    for (int index : polygon)
      appendLittleEndian (out, static_cast<std::int32_t> (index));
  }
  return out;
}

void
savePly (const std::string& path, const Mesh& mesh, PlyEncoding encoding)
{
  const std::string bytes = formatPly (mesh, encoding);
  io_detail::saveOutput (path, bytes);
}

void
savePly (const std::string& path, const Mesh& mesh, const PlyVertexAttributes& attributes, PlyEncoding encoding)
{
  const std::string bytes = formatPly (mesh, encoding, attributes);
  io_detail::saveOutput (path, bytes);
}

} // namespace mlwave
} // namespace pcl
