// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "compare_plan.hpp"

#include <fstream>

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
    Method x{e["name"].get<std::string>(), {}};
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

}  // namespace ifs::cli
