// Plain text clouds: one point per line, "x y z" separated by spaces, tabs, commas or semicolons;
// extra columns (intensity, colour, normals) are ignored and '#' starts a comment. Two common
// variants are understood: a first line naming the columns (x,y,z in any position, as CSV exports
// and CloudCompare's "//X,Y,Z" write them, quoted or not), and a first line holding only the point
// count (.pts), which is then checked against the lines read. A file whose first line holds a
// semicolon is semicolon-separated, and its commas are decimal commas ("2,5;0,1;3": the CSV that
// spreadsheets write in many locales). A UTF-8 byte-order mark is skipped. With a header, a
// comma-separated line with more values than it names columns is an error: silently reading such
// a file column-shifted (decimal commas) would plan a structure that does not exist.
#include <algorithm>
#include <cctype>

#include "cloud_parse.hpp"

namespace fcplan::io::detail {
namespace {

constexpr std::string_view kSeparators = " \t,;";
constexpr std::string_view kSemicolonSeparators = " \t;";  // commas are decimal commas then

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// The columns of x, y, z named by a header line; fails when one is missing. `count`: the columns
// the header names.
std::array<std::size_t, 3> columns_from_header(std::string_view line, std::string_view separators, const std::string& name,
                                               std::size_t ln, std::size_t& count) {
  std::array<std::string_view, 256> tok;
  const std::size_t n = std::min(split_tokens(line, separators, tok.data(), tok.size()), tok.size());
  count = n;
  std::array<std::size_t, 3> col{};
  std::array<bool, 3> found{};
  for (std::size_t i = 0; i < n; ++i) {
    std::string t = lower(tok[i]);
    if (t.size() >= 2 && (t.front() == '"' || t.front() == '\'') && t.back() == t.front()) t = t.substr(1, t.size() - 2);
    if (t.starts_with("//")) t = t.substr(2);
    for (std::size_t a = 0; a < 3; ++a)
      if (!found[a] && t == std::string(1, static_cast<char>('x' + a))) col[a] = i, found[a] = true;
  }
  if (!found[0] || !found[1] || !found[2])
    fail_at_line(name, ln, "expected numbers \"x y z\" or a header naming columns x, y and z, found " + quote(line));
  return col;
}

bool single_count(std::string_view line, std::string_view separators, std::uint64_t& count) {
  std::array<std::string_view, 2> tok;
  if (split_tokens(line, separators, tok.data(), tok.size()) != 1) return false;
  const auto [p, ec] = std::from_chars(tok[0].data(), tok[0].data() + tok[0].size(), count);
  return ec == std::errc() && p == tok[0].data() + tok[0].size();
}

// A number, with a decimal comma when `decimal_comma` ("2,5").
bool parse_value(std::string_view token, bool decimal_comma, double& out) {
  if (!decimal_comma || token.find(',') == std::string_view::npos) return parse_double(token, out);
  std::string dotted(token);
  std::replace(dotted.begin(), dotted.end(), ',', '.');
  return parse_double(dotted, out);
}

}  // namespace

RawCloud parse_text(std::string_view bytes, const std::string& name) {
  RawCloud out;
  out.format = "text";
  out.encoding = "ascii";
  out.points.reserve(bytes.size() / 24 + 1);
  std::array<std::size_t, 3> col{0, 1, 2};
  std::vector<std::string_view> tok(3);
  bool first = true;
  std::uint64_t declared = 0;
  bool have_declared = false;
  std::size_t header_columns = 0;  // 0: no header
  std::string_view separators = kSeparators;
  bool decimal_comma = false;
  if (bytes.starts_with("\xEF\xBB\xBF")) bytes.remove_prefix(3);  // a UTF-8 byte-order mark
  LineCursor cursor(bytes);
  std::string_view line;
  while (cursor.next(line)) {
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    const std::size_t ln = cursor.line_number();
    if (first) {
      first = false;
      // Semicolon-separated: three or more fields between semicolons ("1.0,2.0,3.0;" is not).
      std::array<std::string_view, 3> fields;
      if (split_tokens(line, ";", fields.data(), fields.size()) >= 3) {
        separators = kSemicolonSeparators;
        decimal_comma = true;
      }
      if (single_count(line, separators, declared)) {
        have_declared = true;
        continue;
      }
      double probe = 0.0;
      std::array<std::string_view, 1> head;
      split_tokens(line, separators, head.data(), 1);
      if (!parse_value(head[0], decimal_comma, probe)) {
        col = columns_from_header(line, separators, name, ln, header_columns);
        tok.resize(*std::max_element(col.begin(), col.end()) + 1);
        continue;
      }
    }
    const std::size_t n = split_tokens(line, separators, tok.data(), tok.size());
    if (n < tok.size())
      fail_at_line(name, ln, "expected at least " + std::to_string(tok.size()) + " values (x y z) but found " +
                                 std::to_string(n) + ": " + quote(line));
    // Comma-separated under a header, more values than it names: decimal commas, most likely
    // (extra columns separated otherwise are ignored, as without a header).
    if (header_columns > 0 && n > header_columns && !decimal_comma && line.find(',') != std::string_view::npos)
      fail_at_line(name, ln, "the header names " + std::to_string(header_columns) + " columns but this line holds " +
                                 std::to_string(n) + " values: " + quote(line) +
                                 "; if the numbers use decimal commas, separate the values with semicolons");
    Vec3 p;
    for (std::size_t a = 0; a < 3; ++a)
      if (!parse_value(tok[col[a]], decimal_comma, p[static_cast<int>(a)]))
        fail_at_line(name, ln, std::string(1, static_cast<char>('x' + a)) + " (column " + std::to_string(col[a] + 1) +
                                   ") is not a number: " + quote(tok[col[a]]));
    out.points.push_back(p);
  }
  if (out.points.empty())
    fail_at_line(name, cursor.line_number(), "no points: expected lines of \"x y z\" numbers");
  if (have_declared && declared != out.points.size())
    fail_at_line(name, 1, "the first line declares " + std::to_string(declared) + " points but the file holds " +
                              std::to_string(out.points.size()));
  return out;
}

}  // namespace fcplan::io::detail
