// Reading back what a view.html gives the page: its data block, and the packed arrays in it.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fcplan::test {

using json = nlohmann::json;

inline constexpr const char* kOpen = "<script id=\"fcplan-data\" type=\"application/json\">";

// The data block of a page, parsed.
inline json data_of(const std::string& html) {
  const auto b = html.find(kOpen);
  EXPECT_NE(b, std::string::npos);
  const auto start = b + std::string(kOpen).size();
  const auto end = html.find("</script>", start);
  EXPECT_NE(end, std::string::npos);
  return json::parse(html.substr(start, end - start));
}

inline std::vector<std::uint8_t> unbase64(const std::string& s) {
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    acc = acc << 6 | static_cast<std::uint32_t>(alphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

// A packed array as 32-bit words (little-endian on the page, whatever this machine is).
inline std::vector<std::uint32_t> words(const json& a) {
  const auto bytes = unbase64(a.at("b64").get<std::string>());
  EXPECT_EQ(bytes.size() % 4, 0u);
  std::vector<std::uint32_t> w(bytes.size() / 4);
  for (std::size_t i = 0; i < w.size(); ++i)
    w[i] = bytes[4 * i] | bytes[4 * i + 1] << 8 | bytes[4 * i + 2] << 16 | std::uint32_t(bytes[4 * i + 3]) << 24;
  return w;
}
inline std::vector<float> floats(const json& a) {
  EXPECT_EQ(a.at("dtype"), "f32");
  std::vector<float> f;
  for (auto w : words(a)) f.push_back(std::bit_cast<float>(w));
  return f;
}
inline std::vector<int> ints(const json& a) {
  std::vector<int> v;
  for (auto w : words(a)) v.push_back(static_cast<int>(w));
  return v;
}

}  // namespace fcplan::test
