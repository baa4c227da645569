// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "compare_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include <ifs/core/error.hpp>

namespace ifs::cli {

using nlohmann::json;

std::vector<Method> read_plan(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open plan file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path, std::string("not valid JSON: ") + e.what());
  }
  if (!j.contains("methods") || !j["methods"].is_array() || j["methods"].empty())
    throw InputError(path, "expected {\"methods\": [{\"name\": ..., \"args\": [...]}, ...]}");
  std::vector<Method> m;
  for (const auto& e : j["methods"]) {
    if (!e.is_object() || !e.contains("name") || !e["name"].is_string())
      throw InputError(path, "every method needs a \"name\" string");
    Method x{e["name"].get<std::string>(), {}, "", ""};
    if (e.contains("args")) {
      if (!e["args"].is_array()) throw InputError(path, "method '" + x.name + "': \"args\" must be a list of strings");
      for (const auto& a : e["args"]) {
        if (!a.is_string()) throw InputError(path, "method '" + x.name + "': \"args\" must be a list of strings");
        x.args.push_back(a.get<std::string>());
      }
    }
    m.push_back(std::move(x));
  }
  return m;
}

std::string input_name(const std::string& input) {
  std::filesystem::path p = std::filesystem::path(input).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "dir/" normalises to "dir/"
  return p.filename().empty() ? input : p.filename().string();
}

std::vector<std::string> with_input_name(std::vector<std::string> args, const std::string& input) {
  static const std::string key = "{input_name}";
  const std::string name = input_name(input);
  for (std::string& a : args)
    for (std::size_t at = a.find(key); at != std::string::npos; at = a.find(key, at + name.size()))
      a.replace(at, key.size(), name);
  return args;
}

namespace {

double sweep_number(const std::string& text, const std::string& spec, const char* what) {
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(v))
    throw InvalidArgument("--sweep " + spec + ": " + what + " '" + text + "' is not a number");
  return v;
}

// A sweep value as `ifs run` reads it and the tables show it: the shortest of up to 10
// significant digits (0.03 + 5 * 0.005 is "0.055", not 0.055000000000000007).
std::string sweep_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

Sweep parse_sweep(const std::string& spec, const std::function<std::string(const std::string&)>& type) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InvalidArgument("--sweep '" + spec + "': expected OPTION=FROM:TO:STEP (e.g. ransac-threshold=0.03:0.065:0.005)");
  Sweep s;
  s.option = spec.substr(0, eq);
  if (s.option.rfind("--", 0) != 0) s.option = "--" + s.option;
  std::vector<std::string> parts;
  std::stringstream range(spec.substr(eq + 1));
  for (std::string p; std::getline(range, p, ':');) parts.push_back(p);
  if (parts.size() != 3) throw InvalidArgument("--sweep " + spec + ": expected FROM:TO:STEP after '='");
  const double from = sweep_number(parts[0], spec, "FROM"), to = sweep_number(parts[1], spec, "TO"),
               step = sweep_number(parts[2], spec, "STEP");
  if (!(step > 0)) throw InvalidArgument("--sweep " + spec + ": STEP must be above 0");
  if (to < from) throw InvalidArgument("--sweep " + spec + ": TO is below FROM");
  const double steps = (to - from) / step;
  if (steps + 1 > double(kMaxSweepValues))
    throw InvalidArgument("--sweep " + spec + ": more than " + std::to_string(kMaxSweepValues) + " values");
  const std::string t = type(s.option);  // throws for an option `ifs run` does not have
  if (t != "FLOAT" && t != "INT" && t != "UINT")
    throw InvalidArgument("--sweep " + spec + ": " + s.option + " is not a numeric option of ifs run" +
                          (t.empty() ? " (a flag)" : " (" + t + ")"));
  const std::size_t n = std::size_t(std::floor(steps + 1e-9)) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = from + double(i) * step;
    if (t != "FLOAT" && v != std::round(v))
      throw InvalidArgument("--sweep " + spec + ": " + s.option + " takes whole numbers, not " + sweep_text(v));
    s.values.push_back(sweep_text(v));
    s.numbers.push_back(v);
  }
  return s;
}

std::vector<Method> apply_sweep(const std::vector<Method>& base, const Sweep& s, const std::vector<std::string>& common) {
  const auto sets = [&](const std::vector<std::string>& args) {
    return std::any_of(args.begin(), args.end(),
                       [&](const std::string& a) { return a == s.option || a.rfind(s.option + "=", 0) == 0; });
  };
  if (sets(common)) throw InvalidArgument("--sweep " + s.option + ": --run-option already sets " + s.option);
  std::vector<Method> out;
  for (const Method& m : base) {
    if (sets(m.args)) throw InvalidArgument("--sweep " + s.option + ": method '" + m.name + "' already sets it");
    for (const std::string& v : s.values) {
      Method x = m;
      const std::string label = s.option.substr(2) + "=" + v;
      x.name = base.size() == 1 ? label : m.name + " " + label;
      x.args.push_back(s.option);
      x.args.push_back(v);
      x.base = m.name;
      x.sweep_value = v;
      out.push_back(std::move(x));
    }
  }
  return out;
}

}  // namespace ifs::cli
