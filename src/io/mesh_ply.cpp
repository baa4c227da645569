// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// write_mesh_ply / read_mesh_ply: binary little-endian PLY meshes (byte order written explicitly,
// so the files are the same on any host).
#include <ifs/io/mesh_ply.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/mapping/tsdf.hpp>

namespace ifs {

namespace {

void put_u32(std::vector<char>& buf, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) buf.push_back(char((v >> (8 * i)) & 0xFFu));
}
void put_f32(std::vector<char>& buf, float f) {
  std::uint32_t v = 0;
  std::memcpy(&v, &f, sizeof v);
  put_u32(buf, v);
}
std::uint32_t get_u32(const unsigned char* p) {
  return std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) | (std::uint32_t(p[3]) << 24);
}
float get_f32(const unsigned char* p) {
  const std::uint32_t v = get_u32(p);
  float f = 0.0f;
  std::memcpy(&f, &v, sizeof f);
  return f;
}

/// Bytes of a PLY scalar type, 0 when unknown.
std::size_t type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct Property {
  std::string name, type;
  bool list = false;
  std::string count_type;  // of a list
};
struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> props;
};

}  // namespace

void write_mesh_ply(const std::string& path, const TriangleMesh& mesh) {
  const std::size_t nv = mesh.vertices.size();
  const bool color = !mesh.colors.empty();
  if (color && mesh.colors.size() != nv)
    throw InvalidArgument("write_mesh_ply: " + std::to_string(mesh.colors.size()) + " colours for " +
                          std::to_string(nv) + " vertices");
  for (const auto& t : mesh.triangles)
    for (std::uint32_t i : t)
      if (i >= nv) throw InvalidArgument("write_mesh_ply: vertex index " + std::to_string(i) + " out of range");

  std::ofstream out(path, std::ios::binary);
  if (!out) throw OutputError(path, "cannot open for writing");
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment written by ifs\nelement vertex " << nv
         << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (color) header << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  header << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string h = header.str();
  out.write(h.data(), std::streamsize(h.size()));

  std::vector<char> buf;
  buf.reserve(nv * 15 + mesh.triangles.size() * 13);
  for (std::size_t i = 0; i < nv; ++i) {
    for (int a = 0; a < 3; ++a) put_f32(buf, mesh.vertices[i][a]);
    if (color)
      for (std::uint8_t c : mesh.colors[i]) buf.push_back(char(c));
  }
  for (const auto& t : mesh.triangles) {
    buf.push_back(char(3));
    for (std::uint32_t i : t) put_u32(buf, i);
  }
  out.write(buf.data(), std::streamsize(buf.size()));
  out.flush();
  if (!out) throw OutputError(path, "write failed");
  out.close();
  if (!out) throw OutputError(path, "write failed on close");
}

TriangleMesh read_mesh_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open PLY file");
  auto fail = [&](const std::string& what, std::size_t line = 0) -> void { throw InputError(path, what, line); };

  // ---- header ----
  std::string line;
  std::size_t line_no = 0;
  std::vector<Element> elements;
  bool format_ok = false;
  for (;;) {
    if (!std::getline(in, line)) fail("no end_header: not a complete PLY header");
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      if (line != "ply") fail("not a PLY file (no 'ply' magic)", 1);
      continue;
    }
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "end_header") break;
    if (word == "comment" || word == "obj_info" || word.empty()) continue;
    if (word == "format") {
      std::string fmt, version;
      ls >> fmt >> version;
      if (fmt != "binary_little_endian") fail("unsupported format '" + excerpt(fmt) + "' (binary_little_endian only)", line_no);
      format_ok = true;
    } else if (word == "element") {
      Element e;
      long long count = -1;
      if (!(ls >> e.name >> count) || count < 0) fail("malformed element line", line_no);
      e.count = std::size_t(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) fail("property before any element", line_no);
      Property p;
      std::string t;
      ls >> t;
      if (t == "list") {
        p.list = true;
        ls >> p.count_type >> p.type >> p.name;
        if (type_size(p.count_type) == 0) fail("unknown list count type '" + excerpt(p.count_type) + "'", line_no);
      } else {
        p.type = t;
        ls >> p.name;
      }
      if (p.name.empty() || type_size(p.type) == 0) fail("malformed property line", line_no);
      elements.back().props.push_back(p);
    } else {
      fail("unexpected header line '" + excerpt(line) + "'", line_no);
    }
  }
  if (!format_ok) fail("no format line");

  // ---- body ----
  // The bytes after the header bound every element's count: a header that claims more than the
  // file holds is refused before anything is allocated (4294967295 vertices threw bad_alloc).
  const std::streamoff body_start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff file_end = in.tellg();
  in.seekg(body_start);
  std::size_t left = body_start >= 0 && file_end >= body_start ? std::size_t(file_end - body_start) : 0;
  auto fits = [&](const Element& e, std::size_t bytes_each) {
    if (bytes_each > 0 && e.count > left / bytes_each)
      fail("element " + e.name + " claims " + std::to_string(e.count) + " entries of " + std::to_string(bytes_each) +
           " bytes, more than the " + std::to_string(left) + " bytes the file has after its header");
    left -= e.count * bytes_each;
  };
  TriangleMesh mesh;
  std::vector<unsigned char> rec;
  auto read_bytes = [&](std::size_t n, const std::string& what) {
    rec.resize(n);
    if (n > 0 && !in.read(reinterpret_cast<char*>(rec.data()), std::streamsize(n)))
      fail("truncated: the file ends inside " + what);
  };
  bool have_vertices = false;
  for (const Element& e : elements) {
    if (e.name == "vertex") {
      have_vertices = true;
      std::size_t stride = 0;
      int off[6] = {-1, -1, -1, -1, -1, -1};
      const char* names[6] = {"x", "y", "z", "red", "green", "blue"};
      for (const Property& p : e.props) {
        if (p.list) fail("list property '" + p.name + "' in element vertex is not supported");
        for (int k = 0; k < 6; ++k)
          if (p.name == names[k]) {
            if (p.type != (k < 3 ? "float" : "uchar") && p.type != (k < 3 ? "float32" : "uint8"))
              fail("vertex property '" + p.name + "' must be " + (k < 3 ? "float" : "uchar"));
            off[k] = int(stride);
          }
        stride += type_size(p.type);
      }
      if (off[0] < 0 || off[1] < 0 || off[2] < 0) fail("element vertex lacks float x, y or z");
      const bool color = off[3] >= 0 && off[4] >= 0 && off[5] >= 0;
      fits(e, stride);
      mesh.vertices.reserve(e.count);
      for (std::size_t i = 0; i < e.count; ++i) {
        read_bytes(stride, "vertex " + std::to_string(i));
        mesh.vertices.emplace_back(get_f32(&rec[std::size_t(off[0])]), get_f32(&rec[std::size_t(off[1])]),
                                   get_f32(&rec[std::size_t(off[2])]));
        if (color)
          mesh.colors.push_back({rec[std::size_t(off[3])], rec[std::size_t(off[4])], rec[std::size_t(off[5])]});
      }
    } else if (e.name == "face") {
      if (e.props.size() != 1 || !e.props[0].list ||
          (e.props[0].name != "vertex_indices" && e.props[0].name != "vertex_index") ||
          type_size(e.props[0].count_type) != 1 ||
          (e.props[0].type != "int" && e.props[0].type != "uint" && e.props[0].type != "int32" &&
           e.props[0].type != "uint32"))
        fail("element face must be one 'property list uchar int vertex_indices'");
      fits(e, 13);  // a triangle: its count byte and three 4-byte indices
      mesh.triangles.reserve(e.count);
      for (std::size_t i = 0; i < e.count; ++i) {
        read_bytes(1, "face " + std::to_string(i));
        if (rec[0] != 3) fail("face " + std::to_string(i) + " has " + std::to_string(int(rec[0])) + " vertices, not 3");
        read_bytes(12, "face " + std::to_string(i));
        std::array<std::uint32_t, 3> t{};
        for (int k = 0; k < 3; ++k) {
          t[std::size_t(k)] = get_u32(&rec[std::size_t(4 * k)]);
          if (t[std::size_t(k)] >= mesh.vertices.size())
            fail("face " + std::to_string(i) + ": vertex index " + std::to_string(std::int32_t(t[std::size_t(k)])) +
                 " out of range");
        }
        mesh.triangles.push_back(t);
      }
    } else {
      std::size_t stride = 0;
      for (const Property& p : e.props) {
        if (p.list) fail("list property in element '" + e.name + "' is not supported");
        stride += type_size(p.type);
      }
      fits(e, stride);
      if (stride > 0)
        for (std::size_t i = 0; i < e.count; ++i) read_bytes(stride, "element " + e.name);
    }
  }
  if (!have_vertices) fail("no element vertex");
  return mesh;
}

}  // namespace ifs
