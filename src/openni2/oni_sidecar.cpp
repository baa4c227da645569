// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "oni_sidecar.hpp"

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

#include <ifs/core/error.hpp>

namespace ifs::oni_detail {

namespace {

constexpr const char* kFormat = "ifs-oni-sidecar";

nlohmann::json k_json(const PinholeIntrinsics& k) {
  return {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", k.width}, {"height", k.height}};
}

PinholeIntrinsics k_from(const nlohmann::json& j, const std::string& key, const std::string& file) {
  if (!j.contains(key) || !j[key].is_object()) throw InputError(file, "malformed ifs sidecar: no \"" + key + "\" object");
  const nlohmann::json& o = j[key];
  PinholeIntrinsics k;
  double* fields[] = {&k.fx, &k.fy, &k.cx, &k.cy};
  const char* names[] = {"fx", "fy", "cx", "cy"};
  for (int i = 0; i < 4; ++i) {
    if (!o.contains(names[i]) || !o[names[i]].is_number())
      throw InputError(file, "malformed ifs sidecar: \"" + key + "\" needs a number \"" + names[i] + "\"");
    *fields[i] = o[names[i]].get<double>();
    if (!std::isfinite(*fields[i])) throw InputError(file, "malformed ifs sidecar: \"" + key + "." + names[i] + "\" is not finite");
  }
  if (k.fx == 0.0 || k.fy == 0.0) throw InputError(file, "malformed ifs sidecar: \"" + key + "\" needs non-zero fx and fy");
  for (const char* n : {"width", "height"}) {
    if (!o.contains(n) || !o[n].is_number_integer() || o[n].get<long long>() <= 0 || o[n].get<long long>() > 100000)
      throw InputError(file, "malformed ifs sidecar: \"" + key + "\" needs a positive integer \"" + n + "\"");
  }
  k.width = o["width"].get<int>();
  k.height = o["height"].get<int>();
  return k;
}

}  // namespace

std::string sidecar_path(const std::string& oni_path) { return oni_path + ".json"; }

void write_sidecar(const std::string& file, const std::string& shown, const OniSidecar& s) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["depth_intrinsics"] = k_json(s.depth_intrinsics);
  j["color_registered"] = s.color.registered;
  if (!s.color.registered) j["color_intrinsics"] = k_json(s.color.color_intrinsics);
  j["color_registration"] = s.color.how;
  const std::string text = j.dump(2) + "\n";
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out)
    throw std::runtime_error("cannot write '" + shown + "': " + std::error_code(errno, std::generic_category()).message());
  out.write(text.data(), std::streamsize(text.size()));
  out.flush();
  if (!out) throw std::runtime_error("cannot write '" + shown + "' (disk full?)");
  out.close();
  if (out.fail()) throw std::runtime_error("cannot write '" + shown + "': closing it failed");
}

std::optional<OniSidecar> read_sidecar(const std::string& oni_path) {
  const std::string file = sidecar_path(oni_path);
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "cannot read the ifs sidecar of " + oni_path);
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file, std::string("malformed ifs sidecar: not JSON (") + e.what() + ")");
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    throw InputError(file, std::string("malformed ifs sidecar: no \"format\": \"") + kFormat + "\"");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != 1)
    throw InputError(file, "malformed ifs sidecar: unsupported \"version\" (this ifs reads 1)");
  OniSidecar s;
  s.depth_intrinsics = k_from(j, "depth_intrinsics", file);
  if (!j.contains("color_registered") || !j["color_registered"].is_boolean())
    throw InputError(file, "malformed ifs sidecar: \"color_registered\" must be true or false");
  s.color.registered = j["color_registered"].get<bool>();
  if (!s.color.registered) s.color.color_intrinsics = k_from(j, "color_intrinsics", file);
  if (j.contains("color_registration")) {
    if (!j["color_registration"].is_string())
      throw InputError(file, "malformed ifs sidecar: \"color_registration\" must be a string");
    s.color.how = j["color_registration"].get<std::string>();
  }
  return s;
}

}  // namespace ifs::oni_detail
