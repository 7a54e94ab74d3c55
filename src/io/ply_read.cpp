// PLY (Stanford polygon format): a text header of `element NAME COUNT` blocks each followed by its
// `property TYPE NAME` / `property list COUNT_TYPE ITEM_TYPE NAME` lines, then the elements' data
// in header order, as ascii tokens or binary records of either endianness. The `vertex` element gives
// x, y, z (any property order, any numeric type); a `face` element with a vertex_indices list makes
// the file a mesh (polygons are split into triangle fans). Every other element and property is
// skipped, list properties by their own counts.
#include <algorithm>
#include <cstring>

#include "cloud_parse.hpp"

namespace fcplan::io::detail {
namespace {

constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 36;

struct Property {
  std::string name;
  Scalar type = Scalar::f32;       // the value, or the list items
  bool list = false;
  Scalar count_type = Scalar::u8;  // lists only
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::size_t line = 0;
  bool is_vertex() const { return name == "vertex"; }
  bool is_face() const { return name == "face"; }
};

struct Header {
  std::string format;
  std::vector<Element> elements;
  std::size_t data_offset = 0, data_line = 0;
  std::uint64_t vertices = 0;
  std::array<std::size_t, 3> xyz{};  // property index in the vertex element
  std::ptrdiff_t face_list = -1;     // property index of vertex_indices in the face element
};

bool scalar_named(std::string_view t, Scalar& s) {
  static const std::pair<const char*, Scalar> names[] = {
      {"char", Scalar::i8},   {"int8", Scalar::i8},    {"uchar", Scalar::u8},   {"uint8", Scalar::u8},
      {"short", Scalar::i16}, {"int16", Scalar::i16},  {"ushort", Scalar::u16}, {"uint16", Scalar::u16},
      {"int", Scalar::i32},   {"int32", Scalar::i32},  {"uint", Scalar::u32},   {"uint32", Scalar::u32},
      {"float", Scalar::f32}, {"float32", Scalar::f32}, {"double", Scalar::f64}, {"float64", Scalar::f64}};
  for (const auto& [n, v] : names)
    if (t == n) return s = v, true;
  return false;
}

Scalar scalar_or_fail(std::string_view t, const std::string& name, std::size_t line) {
  Scalar s;
  if (!scalar_named(t, s))
    fail_at_line(name, line, "unknown property type " + quote(t) +
                                 "; expected char, uchar, short, ushort, int, uint, float, double (or int8 ... float64)");
  return s;
}

void add_property(Element& e, const std::string_view* tok, std::size_t n, const std::string& name, std::size_t ln) {
  Property p;
  if (n >= 2 && tok[1] == "list") {
    if (n != 5) fail_at_line(name, ln, "expected: property list COUNT_TYPE ITEM_TYPE NAME");
    p.list = true;
    p.count_type = scalar_or_fail(tok[2], name, ln);
    if (p.count_type == Scalar::f32 || p.count_type == Scalar::f64)
      fail_at_line(name, ln, "a list's count type must be an integer type, not " + quote(tok[2]));
    p.type = scalar_or_fail(tok[3], name, ln);
    p.name = std::string(tok[4]);
  } else {
    if (n != 3) fail_at_line(name, ln, "expected: property TYPE NAME");
    p.type = scalar_or_fail(tok[1], name, ln);
    p.name = std::string(tok[2]);
  }
  e.properties.push_back(p);
}

// Where x, y, z and the face list sit; checks what the readers rely on.
void locate(Header& h, const std::string& name) {
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  for (const Element& e : h.elements) {
    // The indices found here serve every element of that name: a second one would be read with
    // the first's layout (out of bounds when it has fewer properties).
    const Element*& seen = e.is_vertex() ? vertex : face;
    if ((e.is_vertex() || e.is_face()) && seen)
      fail_at_line(name, e.line, "a second \"" + e.name + "\" element (the first is on line " + std::to_string(seen->line) +
                                     "); a PLY cloud or mesh has one vertex and at most one face element");
    if (e.is_face()) face = &e;
    if (e.is_vertex()) {
      vertex = &e;
      h.vertices = e.count;
      // x, y, z in either case (some exporters write X Y Z); the lower-case ones first.
      std::array<bool, 3> found{};
      for (const bool upper : {false, true})
        for (std::size_t i = 0; i < e.properties.size(); ++i)
          for (std::size_t a = 0; a < 3; ++a)
            if (!found[a] && e.properties[i].name == std::string(1, static_cast<char>((upper ? 'X' : 'x') + a))) {
              if (e.properties[i].list) fail_at_line(name, e.line, "vertex property " + e.properties[i].name + " is a list; expected a number");
              found[a] = true, h.xyz[a] = i;
            }
      if (!found[0] || !found[1] || !found[2]) {
        std::string have;
        for (const auto& p : e.properties) have += (have.empty() ? "" : ", ") + p.name;
        fail_at_line(name, e.line, "the vertex element lacks property x, y or z (it has: " + (have.empty() ? "none" : have) + ")");
      }
    }
    if (e.is_face()) {
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        if (e.properties[i].list && (e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index"))
          h.face_list = static_cast<std::ptrdiff_t>(i);
      if (h.face_list < 0 && e.count > 0) fail_at_line(name, e.line, "the face element has no vertex_indices list");
      if (h.face_list >= 0) {
        const Scalar t = e.properties[static_cast<std::size_t>(h.face_list)].type;
        if (t == Scalar::f32 || t == Scalar::f64) fail_at_line(name, e.line, "vertex_indices must be an integer list");
      }
    }
  }
  if (!vertex) fail_at_line(name, h.data_line, "the PLY header has no vertex element");
  if (h.vertices == 0) fail_at_line(name, vertex->line, "the vertex element has zero points; the cloud is empty");
}

Header parse_header(std::string_view bytes, const std::string& name) {
  Header h;
  LineCursor cursor(bytes);
  std::string_view line;
  if (!cursor.next(line) || trim(line) != "ply") fail_at_line(name, 1, "not a PLY file: expected \"ply\" on the first line");
  std::array<std::string_view, 8> tok;
  bool done = false;
  while (!done && cursor.next(line)) {
    const std::size_t ln = cursor.line_number();
    const std::size_t n = split_tokens(trim(line), " \t", tok.data(), tok.size());
    if (n == 0 || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (n != 3 || (tok[1] != "ascii" && tok[1] != "binary_little_endian" && tok[1] != "binary_big_endian"))
        fail_at_line(name, ln, "unknown PLY format " + quote(trim(line)) +
                                   "; expected format ascii|binary_little_endian|binary_big_endian 1.0");
      h.format = std::string(tok[1]);
    } else if (tok[0] == "element") {
      if (n != 3) fail_at_line(name, ln, "expected: element NAME COUNT");
      Element e;
      e.name = std::string(tok[1]), e.line = ln;
      const auto [p, ec] = std::from_chars(tok[2].data(), tok[2].data() + tok[2].size(), e.count);
      if (ec != std::errc() || p != tok[2].data() + tok[2].size() || e.count > kMaxCount)
        fail_at_line(name, ln, "element count " + quote(tok[2]) + " is not a plausible non-negative integer");
      h.elements.push_back(e);
    } else if (tok[0] == "property") {
      if (h.elements.empty()) fail_at_line(name, ln, "a property before any element");
      add_property(h.elements.back(), tok.data(), std::min(n, tok.size()), name, ln);
    } else if (tok[0] == "end_header") {
      h.data_offset = cursor.offset(), h.data_line = ln, done = true;
    } else {
      fail_at_line(name, ln, "not a PLY header line: " + quote(trim(line)) +
                                 "; expected format, element, property, comment or end_header");
    }
  }
  if (!done) fail_at_line(name, cursor.line_number(), "the PLY header ends without end_header");
  if (h.format.empty()) fail_at_line(name, h.data_line, "the PLY header has no format line");
  locate(h, name);
  return h;
}

// Collects a face's polygon as a triangle fan, checking its indices.
class FaceSink {
 public:
  FaceSink(std::uint64_t vertices, RawCloud& out) : vertices_(vertices), out_(out) {}
  void begin() { polygon_.clear(); }
  template <class Fail>
  void add(double index, Fail&& fail) {
    if (!(index >= 0.0) || index >= static_cast<double>(vertices_) || index != std::floor(index))
      fail("face refers to vertex " + std::to_string(index) + " but the vertices are numbered 0 to " + std::to_string(vertices_ - 1));
    polygon_.push_back(static_cast<std::uint32_t>(index));
  }
  void end() {
    if (polygon_.size() < 3) return void(++degenerate_);
    for (std::size_t k = 1; k + 1 < polygon_.size(); ++k) out_.triangles.push_back({polygon_[0], polygon_[k], polygon_[k + 1]});
  }
  std::size_t degenerate() const { return degenerate_; }

 private:
  std::uint64_t vertices_;
  RawCloud& out_;
  std::vector<std::uint32_t> polygon_;
  std::size_t degenerate_ = 0;
};

// ---- binary -------------------------------------------------------------------------------------
class ByteCursor {
 public:
  ByteCursor(std::string_view bytes, std::size_t pos, const std::string& name, bool swap)
      : data_(reinterpret_cast<const unsigned char*>(bytes.data())), size_(bytes.size()), pos_(pos), name_(name), swap_(swap) {}
  const unsigned char* take(std::uint64_t n, const Element& e, std::uint64_t index) {
    if (size_ - pos_ < n)
      fail_at_byte(name_, size_, "the binary data is truncated: " + e.name + " " + std::to_string(index) + " of " +
                                     std::to_string(e.count) + " needs " + std::to_string(n) + " bytes from byte " +
                                     std::to_string(pos_) + " (a header that lies about its counts?)");
    const unsigned char* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  double value(const unsigned char* p, Scalar s) const { return load_scalar(p, s, swap_); }
  std::size_t pos() const { return pos_; }
  std::size_t size() const { return size_; }
  const std::string& name() const { return name_; }

 private:
  const unsigned char* data_;
  std::size_t size_, pos_;
  const std::string& name_;
  bool swap_;
};

void read_binary_element(const Element& e, const Header& h, ByteCursor& in, FaceSink& faces, RawCloud& out) {
  const bool vertex = e.is_vertex(), face = e.is_face() && h.face_list >= 0;
  std::array<std::size_t, 3> at{};  // byte offsets of x, y, z within a fixed vertex record
  std::size_t fixed = 0;
  bool has_list = false;
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    for (std::size_t a = 0; a < 3; ++a)
      if (vertex && h.xyz[a] == i) at[a] = fixed;
    has_list |= e.properties[i].list;
    fixed += scalar_size(e.properties[i].type);
  }
  if (e.properties.empty()) return;  // holds no bytes, however large its count
  if (vertex) out.points.reserve(std::min<std::uint64_t>(e.count, (in.size() - in.pos()) / std::max<std::size_t>(fixed, 1) + 1));
  for (std::uint64_t k = 0; k < e.count; ++k) {
    if (!has_list) {
      const unsigned char* p = in.take(fixed, e, k);
      if (vertex) {
        const auto& props = e.properties;
        out.points.emplace_back(in.value(p + at[0], props[h.xyz[0]].type), in.value(p + at[1], props[h.xyz[1]].type),
                                in.value(p + at[2], props[h.xyz[2]].type));
      }
      continue;
    }
    Vec3 v = Vec3::Zero();
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& prop = e.properties[i];
      if (!prop.list) {
        const unsigned char* p = in.take(scalar_size(prop.type), e, k);
        for (std::size_t a = 0; a < 3; ++a)
          if (vertex && h.xyz[a] == i) v[static_cast<int>(a)] = in.value(p, prop.type);
        continue;
      }
      const double n = in.value(in.take(scalar_size(prop.count_type), e, k), prop.count_type);
      if (n < 0 || n > static_cast<double>(in.size()))
        fail_at_byte(in.name(), in.pos(), "implausible list length " + std::to_string(n) + " in " + e.name + " " + std::to_string(k));
      const std::size_t item = scalar_size(prop.type);
      const unsigned char* items = in.take(static_cast<std::uint64_t>(n) * item, e, k);
      if (face && static_cast<std::ptrdiff_t>(i) == h.face_list) {
        faces.begin();
        for (std::uint64_t j = 0; j < static_cast<std::uint64_t>(n); ++j)
          faces.add(in.value(items + j * item, prop.type), [&](const std::string& m) { fail_at_byte(in.name(), in.pos(), m); });
        faces.end();
      }
    }
    if (vertex) out.points.push_back(v);
  }
}

// ---- ascii --------------------------------------------------------------------------------------
class TokenCursor {
 public:
  TokenCursor(std::string_view text, std::size_t pos, std::size_t line, const std::string& name)
      : text_(text), pos_(pos), line_(line), token_line_(line), name_(name) {}
  std::string_view next(const Element& e, std::uint64_t index) {
    skip_space();
    if (pos_ >= text_.size())
      fail_at_line(name_, token_line_, "the file ends inside " + e.name + " " + std::to_string(index) + " of " +
                                     std::to_string(e.count) + " (truncated file, or a header that lies about its counts)");
    const std::size_t b = pos_;
    token_line_ = line_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(b, pos_ - b);
  }
  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }
  std::size_t line() const { return line_; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  void skip_space() {
    for (; pos_ < text_.size() && is_space(text_[pos_]); ++pos_) line_ += text_[pos_] == '\n';
  }
  std::string_view text_;
  std::size_t pos_, line_, token_line_;  // token_line_: of the last token (where a truncated file ends)
  const std::string& name_;
};

double ascii_number(TokenCursor& in, const Element& e, std::uint64_t k, const std::string& what, const std::string& name) {
  const std::string_view t = in.next(e, k);
  double v = 0.0;
  if (!parse_double(t, v)) fail_at_line(name, in.line(), what + " of " + e.name + " " + std::to_string(k) + " is not a number: " + quote(t));
  return v;
}

void read_ascii_element(const Element& e, const Header& h, TokenCursor& in, FaceSink& faces, RawCloud& out,
                        const std::string& name) {
  const bool vertex = e.is_vertex(), face = e.is_face() && h.face_list >= 0;
  if (e.properties.empty()) return;  // holds no tokens, however large its count
  for (std::uint64_t k = 0; k < e.count; ++k) {
    Vec3 v = Vec3::Zero();
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& prop = e.properties[i];
      if (!prop.list) {
        bool coordinate = false;
        for (std::size_t a = 0; a < 3; ++a)
          if (vertex && h.xyz[a] == i) v[static_cast<int>(a)] = ascii_number(in, e, k, prop.name, name), coordinate = true;
        if (!coordinate) in.next(e, k);
        continue;
      }
      const double n = ascii_number(in, e, k, "the length of list " + prop.name, name);
      if (!(n >= 0.0) || n != std::floor(n) || n > 1e9)
        fail_at_line(name, in.line(), "list " + prop.name + " of " + e.name + " " + std::to_string(k) + " has length " +
                                          quote(std::to_string(n)) + "; expected a non-negative integer");
      const bool indices = face && static_cast<std::ptrdiff_t>(i) == h.face_list;
      if (indices) faces.begin();
      for (std::uint64_t j = 0; j < static_cast<std::uint64_t>(n); ++j) {
        if (!indices) {
          in.next(e, k);
          continue;
        }
        faces.add(ascii_number(in, e, k, "a vertex index", name), [&](const std::string& m) { fail_at_line(name, in.line(), m); });
      }
      if (indices) faces.end();
    }
    if (vertex) out.points.push_back(v);
  }
}

}  // namespace

RawCloud parse_ply(std::string_view bytes, const std::string& name) {
  const Header h = parse_header(bytes, name);
  RawCloud out;
  out.format = "ply";
  out.encoding = h.format;
  FaceSink faces(h.vertices, out);
  if (h.format == "ascii") {
    TokenCursor in(bytes, h.data_offset, h.data_line + 1, name);
    for (const Element& e : h.elements) read_ascii_element(e, h, in, faces, out, name);
    if (!in.at_end()) fail_at_line(name, in.line(), "data after the last element (the header's counts are too small?)");
  } else {
    ByteCursor in(bytes, h.data_offset, name, h.format == "binary_big_endian");
    for (const Element& e : h.elements) read_binary_element(e, h, in, faces, out);
    const std::string_view tail = bytes.substr(in.pos());
    const bool blank = std::all_of(tail.begin(), tail.end(), [](char c) { return c == 0 || c == '\n' || c == '\r'; });
    if (!blank) fail_at_byte(name, in.pos(), std::to_string(tail.size()) + " bytes after the last element (the header's counts are too small?)");
  }
  if (faces.degenerate())
    out.warnings.push_back(std::to_string(faces.degenerate()) + " faces with fewer than 3 vertices skipped");
  return out;
}

}  // namespace fcplan::io::detail
