// SPDX-License-Identifier: MIT
// A minimal reader of lesdem's appended-raw VTK XML files for the tests: the XML header, each
// DataArray's offset and the raw appended bytes of an array, read back bit for bit.
#pragma once
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace lesdem::test {

/// A VTK XML file of appended raw arrays, parsed: its header and each array by name.
struct VtkFile {
  std::string xml;                       // everything before the appended data
  std::vector<unsigned char> bytes;      // whole file
  std::size_t base = 0;                  // first byte after '_'
  struct Array {
    std::string type, name;
    int components;
    std::size_t offset;
  };
  std::vector<Array> arrays;

  explicit VtkFile(const std::filesystem::path& p) : bytes(read(p)) {
    const std::string s(bytes.begin(), bytes.end());
    const std::string marker = "<AppendedData encoding=\"raw\">";
    const auto m = s.find(marker);
    REQUIRE(m != std::string::npos);
    base = s.find('_', m) + 1;
    xml = s.substr(0, m);
    // <DataArray type="T" Name="N" NumberOfComponents="C" format="appended" offset="O"/>
    // (no std::regex: it is slow to compile and warns under the sanitizer preset)
    auto attr = [](const std::string& tag, const std::string& key) {
      const auto at = tag.find(" " + key + "=\"");
      REQUIRE(at != std::string::npos);
      const auto b = at + key.size() + 3;
      return tag.substr(b, tag.find('"', b) - b);
    };
    for (auto at = xml.find("<DataArray "); at != std::string::npos; at = xml.find("<DataArray ", at + 1)) {
      const std::string tag = xml.substr(at, xml.find("/>", at) - at);
      REQUIRE(attr(tag, "format") == "appended");
      arrays.push_back({attr(tag, "type"), attr(tag, "Name"), std::stoi(attr(tag, "NumberOfComponents")),
                        std::stoull(attr(tag, "offset"))});
    }
    REQUIRE(s.substr(s.size() - 28).find("</AppendedData>") != std::string::npos);
  }
  const Array& array(const std::string& name) const {
    for (const auto& a : arrays)
      if (a.name == name) return a;
    FAIL("no DataArray named " << name);
    return arrays.front();
  }
  template <class T>
  std::vector<T> read(const std::string& name) const {
    const Array& a = array(name);
    std::uint64_t n;
    std::memcpy(&n, bytes.data() + base + a.offset, 8);
    REQUIRE(n % sizeof(T) == 0);
    REQUIRE(base + a.offset + 8 + n <= bytes.size());
    std::vector<T> v(n / sizeof(T));
    std::memcpy(v.data(), bytes.data() + base + a.offset + 8, n);
    return v;
  }
  bool has(const std::string& text) const { return xml.find(text) != std::string::npos; }

 private:
  static std::vector<unsigned char> read(const std::filesystem::path& p) {
    std::ifstream is(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
  }
};

}  // namespace lesdem::test
