#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/wrl_io.h>

#include "io/number_format.h"
#include "io/number_parse.h"
#include "io/text_scanner.h"
#include "io/writer_support.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace pcl {
namespace mlwave {

namespace {

constexpr std::string_view kHeader = "#VRML V2.0 utf8";
// Real scene graphs nest a handful of levels; the limit keeps forged input from exhausting the stack.
constexpr int kMaxDepth = 100;

struct Token
{
  enum class Kind { End, Word, String, OpenBrace, CloseBrace, OpenBracket, CloseBracket };
  Kind kind = Kind::End;
  std::string_view text;
  std::size_t line = 0;

  bool isWord (std::string_view word) const { return kind == Kind::Word && text == word; }
};

std::string
quoted (std::string_view text)
{
  return "'" + std::string (text.substr (0, 40)) + (text.size () > 40 ? "...'" : "'");
}

std::string
describe (const Token& token)
{
  switch (token.kind) {
    case Token::Kind::End: return "the end of the file";
    case Token::Kind::String: return "a string";
    case Token::Kind::OpenBrace: return "'{'";
    case Token::Kind::CloseBrace: return "'}'";
    case Token::Kind::OpenBracket: return "'['";
    case Token::Kind::CloseBracket: return "']'";
    case Token::Kind::Word: break;
  }
  return quoted (token.text);
}

/** VRML lexical rules: commas are whitespace, '#' starts a comment outside strings, braces and
  * brackets are tokens of their own, strings are double-quoted with backslash escapes. */
class Tokenizer
{
public:
  Tokenizer (std::string_view text, const std::string& source) : text_ (text), source_ (source) {}

  Token
  next ()
  {
    if (has_peeked_) {
      has_peeked_ = false;
      return peeked_;
    }
    return scan ();
  }

  const Token&
  peek ()
  {
    if (!has_peeked_) {
      peeked_ = scan ();
      has_peeked_ = true;
    }
    return peeked_;
  }

  std::size_t line () const { return line_; }

  [[noreturn]] void
  failAt (std::size_t line, const std::string& message) const
  {
    throw FileError::atLine (source_, line, message);
  }

private:
  Token
  scan ()
  {
    skipBlanksAndComments ();
    Token token;
    token.line = line_;
    if (position_ >= text_.size ())
      return token;
    const char c = text_[position_];
    switch (c) {
      case '{': token.kind = Token::Kind::OpenBrace; break;
      case '}': token.kind = Token::Kind::CloseBrace; break;
      case '[': token.kind = Token::Kind::OpenBracket; break;
      case ']': token.kind = Token::Kind::CloseBracket; break;
      case '"': return scanString ();
      default: {
        const std::size_t begin = position_;
        while (position_ < text_.size () && isWordChar (text_[position_]))
          ++position_;
        token.kind = Token::Kind::Word;
        token.text = text_.substr (begin, position_ - begin);
        return token;
      }
    }
    token.text = text_.substr (position_, 1);
    ++position_;
    return token;
  }

  Token
  scanString ()
  {
    Token token;
    token.kind = Token::Kind::String;
    token.line = line_;
    const std::size_t begin = ++position_;
    while (position_ < text_.size () && text_[position_] != '"') {
      checkByte (text_[position_]);
      if (text_[position_] == '\n')
        ++line_;
      if (text_[position_] == '\\' && position_ + 1 < text_.size ()) {
        ++position_;
        checkByte (text_[position_]);
        if (text_[position_] == '\n')
          ++line_;
      }
      ++position_;
    }
    if (position_ >= text_.size ())
      failAt (token.line, "truncated: string opened at line " + std::to_string (token.line) + " is not closed");
    token.text = text_.substr (begin, position_ - begin);
    ++position_;  // the closing quote
    return token;
  }

  void
  skipBlanksAndComments ()
  {
    while (position_ < text_.size ()) {
      const char c = text_[position_];
      if (c == '\n') {
        ++line_;
        ++position_;
      }
      else if (c == ' ' || c == '\t' || c == '\r' || c == ',' || c == '\f' || c == '\v')
        ++position_;
      else if (c == '#') {
        while (position_ < text_.size () && text_[position_] != '\n') {
          checkByte (text_[position_]);
          ++position_;
        }
      }
      else {
        checkByte (c);
        return;
      }
    }
  }

  static bool
  isWordChar (char c)
  {
    const unsigned char u = static_cast<unsigned char> (c);
    return u > 0x20 && u != 0x7f && c != ',' && c != '#' && c != '"' && c != '{' && c != '}' && c != '[' && c != ']';
  }

  /** Text never holds control bytes other than blanks: the surest sign of binary garbage. */
  void
  checkByte (char c) const
  {
    const unsigned char u = static_cast<unsigned char> (c);
    if (u == 0)
      failAt (line_, "binary data (NUL byte) in a text file");
    if ((u < 0x20 && c != '\n' && c != '\t' && c != '\r' && c != '\f' && c != '\v') || u == 0x7f) {
      char hex[8];
      std::snprintf (hex, sizeof (hex), "0x%02x", u);
      failAt (line_, std::string ("binary data (byte ") + hex + ") in a text file");
    }
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t position_ = 0;
  std::size_t line_ = 1;
  Token peeked_;
  bool has_peeked_ = false;
};

using Values = std::shared_ptr<const std::vector<double>>;

/** A DEF'd node: its type, and its numbers for the node types that carry geometry. */
struct Definition
{
  std::string type;
  Values values;
};

/** One coordIndex or texCoordIndex field, split into polygons, with the line of its largest index
  * kept so that a range error can name it once the node's points are known. */
struct IndexField
{
  bool present = false;
  std::size_t line = 0;
  PolygonList polygons;
  long long max_index = -1;
  std::size_t max_line = 0;
};

struct IndexedFaceSet
{
  std::size_t line = 0;
  Values coords, texcoords, normals;
  IndexField coord_index, texcoord_index;
  bool has_normal_index = false;
  std::vector<long long> normal_index;  // flat, -1 separators kept
  bool normal_per_vertex = true;
};

class WrlParser
{
public:
  WrlParser (std::string_view text, const std::string& source) : tokens_ (text, source), text_size_ (text.size ()), source_ (source) {}

  Mesh
  parse ()
  {
    for (;;) {
      const Token token = tokens_.next ();
      if (token.kind == Token::Kind::End)
        break;
      if (token.kind == Token::Kind::CloseBrace || token.kind == Token::Kind::CloseBracket)
        tokens_.failAt (token.line, "unbalanced brackets: " + describe (token) + " without an opening bracket");
      walk (token, 0);
    }
    if (shapes_.empty ())
      throw FileError (source_, "no IndexedFaceSet in the file");
    return merge ();
  }

private:
  // ---- generic walking -------------------------------------------------------------------

  /** Handles one token of a node body or field value that no known field claims. */
  void
  walk (const Token& token, int depth)
  {
    switch (token.kind) {
      case Token::Kind::OpenBrace: walkBlock (token, depth + 1); return;
      case Token::Kind::OpenBracket: walkBlock (token, depth + 1); return;
      case Token::Kind::Word: break;
      default: return;  // strings; closers are the caller's business
    }
    if (token.text == "DEF") {
      const Token name = requireWord ("a name after DEF");
      const Token type = requireWord ("a node type after DEF " + std::string (name.text));
      parseNode (type, std::string (name.text), depth);
    }
    else if (token.text == "USE") {
      const Token name = requireWord ("a name after USE");
      lookUp (name);
    }
    else if (token.text == "PROTO") {
      requireWord ("a name after PROTO");
      skipBalanced (require (Token::Kind::OpenBracket, "'[' of the PROTO interface"));
      skipBalanced (require (Token::Kind::OpenBrace, "'{' of the PROTO body"));
    }
    else if (token.text == "EXTERNPROTO") {
      requireWord ("a name after EXTERNPROTO");
      skipBalanced (require (Token::Kind::OpenBracket, "'[' of the EXTERNPROTO interface"));
      const Token url = tokens_.next ();
      if (url.kind == Token::Kind::OpenBracket)
        skipBalanced (url);
      else if (url.kind != Token::Kind::String)
        tokens_.failAt (url.line, "expected the EXTERNPROTO url, got " + describe (url));
    }
    else if (tokens_.peek ().kind == Token::Kind::OpenBrace) {
      parseNode (token, "", depth);
    }
    // Anything else is a field name or a scalar value: nothing to collect.
  }

  /** Walks the content of a '{' or '[' up to its matching closer. */
  void
  walkBlock (const Token& open, int depth)
  {
    checkDepth (open, depth);
    const Token::Kind closer = open.kind == Token::Kind::OpenBrace ? Token::Kind::CloseBrace : Token::Kind::CloseBracket;
    for (;;) {
      const Token token = tokens_.next ();
      if (token.kind == closer)
        return;
      checkNotEndOrStrayCloser (token, open);
      walk (token, depth);
    }
  }

  /** Skips a bracketed block without interpreting it (PROTO declarations). */
  void
  skipBalanced (const Token& open)
  {
    std::vector<Token> stack {open};
    while (!stack.empty ()) {
      const Token token = tokens_.next ();
      if (token.kind == Token::Kind::OpenBrace || token.kind == Token::Kind::OpenBracket) {
        if (stack.size () >= 100000)
          tokens_.failAt (token.line, "brackets nested deeper than 100000 levels");
        stack.push_back (token);
      }
      else if (token.kind == Token::Kind::CloseBrace || token.kind == Token::Kind::CloseBracket) {
        checkNotEndOrStrayCloser (token, stack.back (), true);
        stack.pop_back ();
      }
      else if (token.kind == Token::Kind::End)
        checkNotEndOrStrayCloser (token, stack.back ());
    }
  }

  /** Fails on the end of the file or a closer that does not match \a open (when it does and
    * \a closer_ok, returns). */
  void
  checkNotEndOrStrayCloser (const Token& token, const Token& open, bool closer_ok = false)
  {
    const char* opener = open.kind == Token::Kind::OpenBrace ? "'{'" : "'['";
    if (token.kind == Token::Kind::End)
      tokens_.failAt (token.line, std::string ("truncated: ") + opener + " opened at line " + std::to_string (open.line) +
                                    " is not closed");
    const bool closes_brace = token.kind == Token::Kind::CloseBrace;
    const bool closes_bracket = token.kind == Token::Kind::CloseBracket;
    if (!closes_brace && !closes_bracket)
      return;
    const bool matches = closes_brace == (open.kind == Token::Kind::OpenBrace);
    if (!matches || !closer_ok)
      tokens_.failAt (token.line, "unbalanced brackets: " + describe (token) + " closes " + opener + " opened at line " +
                                    std::to_string (open.line));
  }

  void
  checkDepth (const Token& token, int depth)
  {
    if (depth > kMaxDepth)
      tokens_.failAt (token.line, "nodes nested deeper than " + std::to_string (kMaxDepth) + " levels");
  }

  // ---- nodes ---------------------------------------------------------------------------

  /** Parses the node whose type is \a type (its '{' comes next) and records it under \a def_name. */
  void
  parseNode (const Token& type, const std::string& def_name, int depth)
  {
    const Token open = require (Token::Kind::OpenBrace, "'{' after node type " + std::string (type.text));
    checkDepth (open, depth + 1);
    Definition definition {std::string (type.text), nullptr};
    if (type.text == "IndexedFaceSet")
      parseIndexedFaceSet (open, depth + 1);
    else if (type.text == "Coordinate" || type.text == "TextureCoordinate" || type.text == "Normal")
      definition.values = parsePointNode (type.text, open, depth + 1);
    else
      walkBlock (open, depth + 1);
    if (!def_name.empty ())
      definitions_[def_name] = std::move (definition);
  }

  /** The numbers of a Coordinate (point, 3 per tuple), TextureCoordinate (point, 2) or Normal
    * (vector, 3) node whose '{' has been read. */
  Values
  parsePointNode (std::string_view type, const Token& open, int depth)
  {
    const std::size_t dimension = type == "TextureCoordinate" ? 2 : 3;
    const std::string_view field = type == "Normal" ? "vector" : "point";
    auto values = std::make_shared<std::vector<double>> ();
    std::size_t field_line = open.line;
    for (;;) {
      const Token token = tokens_.next ();
      if (token.kind == Token::Kind::CloseBrace)
        break;
      checkNotEndOrStrayCloser (token, open);
      if (token.isWord (field)) {
        field_line = token.line;
        values->clear ();
        parseNumbers (*values, dimension, field);
      }
      else
        walk (token, depth);
    }
    if (values->size () % dimension != 0)
      tokens_.failAt (field_line, std::string (type) + " " + std::string (field) + " holds " +
                                    std::to_string (values->size ()) + " numbers, not whole " +
                                    std::to_string (dimension) + "-tuples");
    return values;
  }

  /** An MFVec3f / MFVec2f value: "[ a b c, ... ]" or one bare tuple. */
  void
  parseNumbers (std::vector<double>& values, std::size_t dimension, std::string_view field)
  {
    const Token first = tokens_.next ();
    if (first.kind == Token::Kind::Word) {
      values.push_back (toDouble (first, field));
      for (std::size_t k = 1; k < dimension; ++k)
        values.push_back (toDouble (requireWord ("a number in " + std::string (field)), field));
      return;
    }
    if (first.kind != Token::Kind::OpenBracket)
      tokens_.failAt (first.line, "expected '[' after " + std::string (field) + ", got " + describe (first));
    for (;;) {
      const Token token = tokens_.next ();
      if (token.kind == Token::Kind::CloseBracket)
        return;
      checkNotEndOrStrayCloser (token, first);
      if (token.kind != Token::Kind::Word)
        tokens_.failAt (token.line, "expected a number in " + std::string (field) + ", got " + describe (token));
      values.push_back (toDouble (token, field));
    }
  }

  void
  parseIndexedFaceSet (const Token& open, int depth)
  {
    IndexedFaceSet shape;
    shape.line = open.line;
    for (;;) {
      const Token token = tokens_.next ();
      if (token.kind == Token::Kind::CloseBrace)
        break;
      checkNotEndOrStrayCloser (token, open);
      if (token.isWord ("coord"))
        shape.coords = parseNodeField (token, "Coordinate", depth);
      else if (token.isWord ("texCoord"))
        shape.texcoords = parseNodeField (token, "TextureCoordinate", depth);
      else if (token.isWord ("normal"))
        shape.normals = parseNodeField (token, "Normal", depth);
      else if (token.isWord ("coordIndex"))
        parsePolygons (token, shape.coord_index);
      else if (token.isWord ("texCoordIndex"))
        parsePolygons (token, shape.texcoord_index);
      else if (token.isWord ("normalIndex")) {
        shape.has_normal_index = true;
        shape.normal_index.clear ();
        parseIntegers (token, [&] (long long value, std::size_t) { shape.normal_index.push_back (value); });
      }
      else if (token.isWord ("normalPerVertex"))
        shape.normal_per_vertex = parseBool (token);
      else
        walk (token, depth);
    }
    checkIndexedFaceSet (shape);
    shapes_.push_back (std::move (shape));
  }

  /** An SFNode field that must hold a node of \a type (or NULL, or USE of one). */
  Values
  parseNodeField (const Token& field, std::string_view type, int depth)
  {
    Token token = requireWord ("a " + std::string (type) + " node after " + std::string (field.text));
    if (token.text == "NULL")
      return nullptr;
    if (token.text == "USE") {
      const Definition& definition = lookUp (requireWord ("a name after USE"));
      if (definition.type != type)
        tokens_.failAt (token.line, "USE names a " + definition.type + " node where " + std::string (field.text) +
                                      " needs a " + std::string (type));
      return definition.values;
    }
    std::string def_name;
    if (token.text == "DEF") {
      def_name = std::string (requireWord ("a name after DEF").text);
      token = requireWord ("a node type after DEF " + def_name);
    }
    if (token.text != type)
      tokens_.failAt (token.line, "expected a " + std::string (type) + " node after " + std::string (field.text) +
                                    ", got " + describe (token));
    const Token open = require (Token::Kind::OpenBrace, "'{' after " + std::string (type));
    checkDepth (open, depth + 1);
    Values values = parsePointNode (type, open, depth + 1);
    if (!def_name.empty ())
      definitions_[def_name] = Definition {std::string (type), values};
    return values;
  }

  /** An MFInt32 value, "[ i j k ... ]" or one bare integer; \a visit gets each value and its line. */
  template <typename Visit> std::size_t
  parseIntegers (const Token& field, Visit visit)
  {
    const Token first = tokens_.next ();
    if (first.kind == Token::Kind::Word) {
      visit (toInteger (first, field.text), first.line);
      return first.line;
    }
    if (first.kind != Token::Kind::OpenBracket)
      tokens_.failAt (first.line, "expected '[' after " + std::string (field.text) + ", got " + describe (first));
    for (;;) {
      const Token token = tokens_.next ();
      if (token.kind == Token::Kind::CloseBracket)
        return token.line;
      checkNotEndOrStrayCloser (token, first);
      if (token.kind != Token::Kind::Word)
        tokens_.failAt (token.line, "expected an integer in " + std::string (field.text) + ", got " + describe (token));
      visit (toInteger (token, field.text), token.line);
    }
  }

  /** coordIndex / texCoordIndex: polygons separated by -1 (the last one may lack it). */
  void
  parsePolygons (const Token& field, IndexField& result)
  {
    result = IndexField ();
    result.present = true;
    result.line = field.line;
    std::vector<int> polygon;
    const auto close = [&] (std::size_t line) {
      if (polygon.size () < 3)
        tokens_.failAt (line, "polygon with " + std::to_string (polygon.size ()) + " vertices in " +
                                std::string (field.text) + " (at least 3 needed)");
      result.polygons.add (polygon.begin (), polygon.end ());
      polygon.clear ();
    };
    const std::size_t end_line = parseIntegers (field, [&] (long long value, std::size_t line) {
      if (value == -1) {
        close (line);
        return;
      }
      if (value < -1 || value > std::numeric_limits<int>::max ())
        tokens_.failAt (line, std::string (field.text) + " " + std::to_string (value) + " out of range");
      if (value > result.max_index) {
        result.max_index = value;
        result.max_line = line;
      }
      polygon.push_back (static_cast<int> (value));
    });
    if (!polygon.empty ())
      close (end_line);
  }

  bool
  parseBool (const Token& field)
  {
    const Token value = requireWord ("TRUE or FALSE after " + std::string (field.text));
    if (value.text != "TRUE" && value.text != "FALSE")
      tokens_.failAt (value.line, "expected TRUE or FALSE after " + std::string (field.text) + ", got " + describe (value));
    return value.text == "TRUE";
  }

  /** Range and structure checks, once all fields of the node are known (their order is free). */
  void
  checkIndexedFaceSet (const IndexedFaceSet& shape)
  {
    const long long points = shape.coords ? static_cast<long long> (shape.coords->size () / 3) : 0;
    if (shape.coord_index.max_index >= points)
      tokens_.failAt (shape.coord_index.max_line, "coordIndex " + std::to_string (shape.coord_index.max_index) +
                                                    " out of range: the Coordinate has " + std::to_string (points) +
                                                    " points");
    if (!shape.texcoords)
      return;
    const long long texcoords = static_cast<long long> (shape.texcoords->size () / 2);
    const IndexField& own = shape.texcoord_index;
    if (own.present && !own.polygons.empty ()) {
      const PolygonList& faces = shape.coord_index.polygons;
      if (own.polygons.size () != faces.size ())
        tokens_.failAt (own.line, "texCoordIndex has " + std::to_string (own.polygons.size ()) + " polygons, coordIndex " +
                                    std::to_string (faces.size ()));
      for (std::size_t f = 0; f < faces.size (); ++f)
        if (own.polygons[f].size () != faces[f].size ())
          tokens_.failAt (own.line, "texCoordIndex polygon " + std::to_string (f) + " has " +
                                      std::to_string (own.polygons[f].size ()) + " corners, coordIndex " +
                                      std::to_string (faces[f].size ()));
      if (own.max_index >= texcoords)
        tokens_.failAt (own.max_line, "texCoordIndex " + std::to_string (own.max_index) +
                                        " out of range: the TextureCoordinate has " + std::to_string (texcoords) +
                                        " points");
    }
    else if (shape.coord_index.max_index >= texcoords)
      tokens_.failAt (shape.coord_index.max_line, "coordIndex " + std::to_string (shape.coord_index.max_index) +
                                                    " (also the texture index) out of range: the TextureCoordinate has " +
                                                    std::to_string (texcoords) + " points");
  }

  // ---- merging -------------------------------------------------------------------------

  static bool
  hasUsableNormals (const IndexedFaceSet& shape)
  {
    if (!shape.normals || !shape.normal_per_vertex)
      return false;
    const std::size_t points = shape.coords ? shape.coords->size () / 3 : 0;
    if (shape.normals->size () / 3 != points)
      return false;
    if (!shape.has_normal_index || shape.normal_index.empty ())
      return true;
    // normalIndex equal to coordIndex (a trailing -1 on either side aside) is per-vertex too.
    std::vector<long long> coord_flat;
    const PolygonList& faces = shape.coord_index.polygons;
    for (std::size_t f = 0; f < faces.size (); ++f) {
      coord_flat.insert (coord_flat.end (), faces[f].begin (), faces[f].end ());
      coord_flat.push_back (-1);
    }
    std::vector<long long> normal_flat = shape.normal_index;
    if (normal_flat.empty () || normal_flat.back () != -1)
      normal_flat.push_back (-1);
    return normal_flat == coord_flat;
  }

  static Eigen::Map<const Eigen::MatrixXd>
  columns (const Values& values, Eigen::Index rows)
  {
    static const std::vector<double> none;
    const std::vector<double>& data = values ? *values : none;
    return {data.data (), rows, static_cast<Eigen::Index> (data.size ()) / rows};
  }

  static void
  appendShifted (PolygonList& target, const PolygonList& source, int offset, std::vector<int>& scratch)
  {
    for (std::size_t f = 0; f < source.size (); ++f) {
      scratch.clear ();
      for (int index : source[f])
        scratch.push_back (index + offset);
      target.add (scratch.begin (), scratch.end ());
    }
  }

  Mesh
  merge ()
  {
    bool textured = true, with_normals = true;
    std::size_t vertices = 0, texcoords = 0, numbers = 0;
    for (const IndexedFaceSet& shape : shapes_) {
      textured = textured && shape.texcoords;
      with_normals = with_normals && hasUsableNormals (shape);
      vertices += shape.coords ? shape.coords->size () / 3 : 0;
      texcoords += shape.texcoords ? shape.texcoords->size () / 2 : 0;
      numbers += (shape.coords ? shape.coords->size () : 0) + (shape.texcoords ? shape.texcoords->size () : 0) +
                 (shape.normals ? shape.normals->size () : 0);
    }
    // Nodes shared with USE are stored once but copied per IndexedFaceSet; a forged file could
    // multiply a large node many times. Unshared numbers take at least two bytes each.
    if (numbers > text_size_ || vertices > static_cast<std::size_t> (std::numeric_limits<int>::max ()) ||
        texcoords > static_cast<std::size_t> (std::numeric_limits<int>::max ()))
      throw FileError (source_, "shared (USE) nodes would make the mesh hold " + std::to_string (numbers) +
                                  " numbers, more than the file's " + std::to_string (text_size_) + " bytes");

    Mesh mesh;
    mesh.unit = LengthUnit::Millimetre;
    mesh.vertices.resize (3, static_cast<Eigen::Index> (vertices));
    if (textured)
      mesh.texcoords.resize (2, static_cast<Eigen::Index> (texcoords));
    if (with_normals)
      mesh.normals.resize (3, static_cast<Eigen::Index> (vertices));
    Eigen::Index vertex_offset = 0, texcoord_offset = 0;
    std::vector<int> scratch;
    for (const IndexedFaceSet& shape : shapes_) {
      const auto points = columns (shape.coords, 3);
      mesh.vertices.middleCols (vertex_offset, points.cols ()) = points;
      appendShifted (mesh.faces, shape.coord_index.polygons, static_cast<int> (vertex_offset), scratch);
      if (with_normals)
        mesh.normals.middleCols (vertex_offset, points.cols ()) = columns (shape.normals, 3);
      if (textured) {
        const auto uv = columns (shape.texcoords, 2);
        mesh.texcoords.middleCols (texcoord_offset, uv.cols ()) = uv;
        const IndexField& own = shape.texcoord_index;
        const PolygonList& texture_polygons =
          own.present && !own.polygons.empty () ? own.polygons : shape.coord_index.polygons;
        appendShifted (mesh.texcoord_faces, texture_polygons, static_cast<int> (texcoord_offset), scratch);
        texcoord_offset += uv.cols ();
      }
      vertex_offset += points.cols ();
    }
    return mesh;
  }

  // ---- tokens --------------------------------------------------------------------------

  Token
  require (Token::Kind kind, const std::string& what)
  {
    const Token token = tokens_.next ();
    if (token.kind != kind)
      tokens_.failAt (token.line, (token.kind == Token::Kind::End ? "truncated: expected " : "expected ") + what +
                                    ", got " + describe (token));
    return token;
  }

  Token requireWord (const std::string& what) { return require (Token::Kind::Word, what); }

  const Definition&
  lookUp (const Token& name)
  {
    const auto it = definitions_.find (std::string (name.text));
    if (it == definitions_.end ())
      tokens_.failAt (name.line, "USE of undefined name " + quoted (name.text));
    return it->second;
  }

  double
  toDouble (const Token& token, std::string_view field)
  {
    double value = 0.0;
    if (!io_detail::parseDoubleToken (token.text, value))
      tokens_.failAt (token.line, "expected a number in " + std::string (field) + ", got " + quoted (token.text));
    if (!std::isfinite (value))
      tokens_.failAt (token.line, "number in " + std::string (field) + " is not finite: " + quoted (token.text));
    return value;
  }

  long long
  toInteger (const Token& token, std::string_view field)
  {
    std::string_view digits = token.text;
    bool negative = false;
    if (!digits.empty () && (digits.front () == '+' || digits.front () == '-')) {
      negative = digits.front () == '-';
      digits.remove_prefix (1);
    }
    int base = 10;
    if (digits.size () > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
      base = 16;  // SFInt32 allows hexadecimal
      digits.remove_prefix (2);
    }
    unsigned long long magnitude = 0;
    const auto result = std::from_chars (digits.data (), digits.data () + digits.size (), magnitude, base);
    if (digits.empty () || result.ptr != digits.data () + digits.size () || result.ec == std::errc::invalid_argument)
      tokens_.failAt (token.line, "expected an integer in " + std::string (field) + ", got " + quoted (token.text));
    if (result.ec == std::errc::result_out_of_range || magnitude > static_cast<unsigned long long> (std::numeric_limits<int>::max ()) + 1)
      tokens_.failAt (token.line, std::string (field) + " " + quoted (token.text) + " out of range");
    return negative ? -static_cast<long long> (magnitude) : static_cast<long long> (magnitude);
  }

  Tokenizer tokens_;
  std::size_t text_size_;
  const std::string& source_;
  std::unordered_map<std::string, Definition> definitions_;
  std::vector<IndexedFaceSet> shapes_;
};

void
checkHeader (std::string_view text, const std::string& source)
{
  io_detail::rejectEmptyText (text, source);
  std::string_view first_line = text.substr (0, text.find ('\n'));
  if (!first_line.empty () && first_line.back () == '\r')
    first_line.remove_suffix (1);
  if (first_line.substr (0, kHeader.size ()) == kHeader)
    return;
  if (first_line.substr (0, 5) == "#VRML")
    throw FileError::atLine (source, 1, "not a VRML 2.0 file: header " + quoted (first_line));
  throw FileError::atLine (source, 1, "missing '#VRML V2.0 utf8' header");
}

void
appendVrmlString (std::string& out, const std::string& text)
{
  out += '"';
  for (char c : text) {
    if (c == '"' || c == '\\')
      out += '\\';
    out += c;
  }
  out += '"';
}

/** "[\n<indent>a b c,\n...\n<indent-2>]" for the columns of \a values. */
template <typename Matrix> void
appendTuples (std::string& out, const Matrix& values, const std::string& indent)
{
  out += "[\n";
  for (Eigen::Index i = 0; i < values.cols (); ++i) {
    out += indent;
    io_detail::appendNumbers (out, values.col (i));
    out += i + 1 < values.cols () ? ",\n" : "\n";
  }
  out.append (indent, 0, indent.size () - 2);
  out += "]\n";
}

void
appendPolygons (std::string& out, const PolygonList& polygons, const std::string& indent)
{
  out += "[\n";
  for (std::size_t f = 0; f < polygons.size (); ++f) {
    out += indent;
    for (int index : polygons[f]) {
      io_detail::appendNumber (out, index);
      out += ' ';
    }
    out += f + 1 < polygons.size () ? "-1,\n" : "-1\n";
  }
  out.append (indent, 0, indent.size () - 2);
  out += "]\n";
}

} // namespace

Mesh
parseWrl (std::string_view text, const std::string& source)
{
  checkHeader (text, source);
  return WrlParser (text, source).parse ();
}

Mesh
loadWrl (const std::string& path)
{
  return parseWrl (readFileBytes (path), path);
}

std::string
formatWrl (const Mesh& mesh, const WrlWriteOptions& options)
{
  io_detail::validateForOutput (mesh, "VRML output", true);
  std::string out;
  out.reserve (static_cast<std::size_t> (mesh.numVertices ()) * 48 + mesh.faces.indices ().size () * 16 +
               static_cast<std::size_t> (mesh.texcoords.cols ()) * 32);
  out += kHeader;
  out += "\n# pcl_mlwave\nShape {\n";
  if (!options.texture_url.empty ()) {
    out += "  appearance Appearance {\n    texture ImageTexture { url ";
    appendVrmlString (out, options.texture_url);
    out += " }\n  }\n";
  }
  out += "  geometry IndexedFaceSet {\n    solid FALSE\n    coord Coordinate {\n      point ";
  appendTuples (out, mesh.vertices, "        ");
  out += "    }\n    coordIndex ";
  appendPolygons (out, mesh.faces, "      ");
  // Texture coordinates without texture polygons only make sense (and read back) for a point set.
  const bool with_texture_polygons = !mesh.texcoord_faces.empty ();
  if (mesh.hasTexcoords () && (with_texture_polygons || mesh.faces.empty ())) {
    out += "    texCoord TextureCoordinate {\n      point ";
    appendTuples (out, mesh.texcoords, "        ");
    out += "    }\n";
    if (with_texture_polygons) {
      out += "    texCoordIndex ";
      appendPolygons (out, mesh.texcoord_faces, "      ");
    }
  }
  if (mesh.hasNormals ()) {
    out += "    normal Normal {\n      vector ";
    appendTuples (out, mesh.normals, "        ");
    out += "    }\n";
  }
  out += "  }\n}\n";
  return out;
}

void
saveWrl (const std::string& path, const Mesh& mesh, const WrlWriteOptions& options)
{
  const std::string text = formatWrl (mesh, options);
  io_detail::saveOutput (path, text);
}

} // namespace mlwave
} // namespace pcl
