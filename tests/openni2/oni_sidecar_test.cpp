// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The .oni.json sidecar: write_oni keeps the exact depth intrinsics and the color registration
// of its source, open_oni reads them back (OpenNI2 still plays the .oni), a malformed sidecar is
// an error naming it, the option wins.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <ifs/core/error.hpp>
#include <ifs/openni2/oni.hpp>
#include <ifs/opencv/folder_sources.hpp>
#include <ifs/pipeline/decorators.hpp>

#include "oni_test_util.hpp"
#include "test_data.hpp"

namespace ifs {
namespace {

namespace fs = std::filesystem;

// The test's own scratch folder (test::scratch, emptied when the test first asks for it).
fs::path process_dir() {
  static const fs::path p = test::scratch("oni_sidecar");
  return p;
}

/// The first 5 frames of 7-Scenes (the folder source: measured unregistered) as an .oni.
std::string seven_scenes_oni(const std::string& name) {
  RangeOptions ro;
  ro.last = 4;
  RangeSource src(open_folder(test::data("7scenes-seq").string()), ro);
  const std::string out = (process_dir() / name).string();
  EXPECT_EQ(write_oni(src, out), 5u);
  return out;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string slurp_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

TEST(OniSidecar, RoundTripKeepsIntrinsicsAndTheFlag) {
  const std::string oni = seven_scenes_oni("7s.oni");
  ASSERT_TRUE(fs::exists(oni + ".json"));
  const nlohmann::json j = read_json(oni + ".json");
  EXPECT_EQ(j["format"], "ifs-oni-sidecar");
  EXPECT_EQ(j["color_registered"], false);
  EXPECT_DOUBLE_EQ(j["depth_intrinsics"]["fx"].get<double>(), 585.0);
  EXPECT_DOUBLE_EQ(j["color_intrinsics"]["fx"].get<double>(), 525.0);
  EXPECT_EQ(j["color_registration"].get<std::string>().rfind("measured (", 0), 0u) << j.dump();

  auto src = open_oni(oni);
  const ColorRegistration* r = find_color_registration(*src);
  ASSERT_NE(r, nullptr);
  EXPECT_FALSE(r->registered);
  EXPECT_EQ(r->how.rfind("recorded in " + oni + ".json (measured (", 0), 0u) << r->how;
  std::size_t n = 0;
  while (auto f = src->next()) {
    ++n;
    EXPECT_DOUBLE_EQ(f->intrinsics.fx, 585.0);
    EXPECT_DOUBLE_EQ(f->intrinsics.cx, 320.0);  // exact: a field of view alone gives 319.5
    EXPECT_DOUBLE_EQ(f->intrinsics.cy, 240.0);
    EXPECT_FALSE(f->color_registered());
    EXPECT_DOUBLE_EQ(f->color_intrinsics.fx, 525.0);
    EXPECT_DOUBLE_EQ(f->color_intrinsics.cy, 240.0);
    EXPECT_EQ(f->color_intrinsics.width, 640);
  }
  EXPECT_EQ(n, 5u);  // OpenNI2 still plays every frame
}

TEST(OniSidecar, RegisteredSourceStaysRegistered) {
  test::SevenScenesFrames frames(3);  // the tests' own reader: no color intrinsics, registered
  const std::string oni = (process_dir() / "registered.oni").string();
  ASSERT_EQ(write_oni(frames, oni), 3u);
  EXPECT_EQ(read_json(oni + ".json")["color_registered"], true);
  EXPECT_FALSE(read_json(oni + ".json").contains("color_intrinsics"));
  auto src = open_oni(oni);
  const auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->color_registered());
  EXPECT_DOUBLE_EQ(f->intrinsics.cx, 320.0);
  EXPECT_TRUE(find_color_registration(*src)->registered);
}

TEST(OniSidecar, OptionWinsOverTheSidecar) {
  const std::string oni = seven_scenes_oni("option.oni");
  OniOptions o;
  o.color_intrinsics = PinholeIntrinsics{};
  auto src = open_oni(oni, o);
  EXPECT_EQ(find_color_registration(*src)->how, "option (--color-intrinsics)");
  EXPECT_TRUE(src->next()->color_registered());
}

TEST(OniSidecar, WithoutSidecarColorIsAssumedRegistered) {
  const std::string oni = seven_scenes_oni("bare.oni");
  fs::remove(oni + ".json");
  auto src = open_oni(oni);
  EXPECT_EQ(find_color_registration(*src)->how.rfind("assumed (no sidecar", 0), 0u);
  const auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->color_registered());
  EXPECT_DOUBLE_EQ(f->intrinsics.cx, 319.5);  // from the field of view
}

void expect_malformed(const std::string& oni, const std::string& text, const std::string& reason) {
  write_text(oni + ".json", text);
  try {
    open_oni(oni);
    ADD_FAILURE() << "no error for sidecar " << text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(oni + ".json"), std::string::npos) << what;
    EXPECT_NE(what.find("malformed ifs sidecar"), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
  }
}

TEST(OniSidecar, MalformedSidecarIsAnErrorNamingIt) {
  const std::string oni = seven_scenes_oni("bad.oni");
  const std::string good = slurp_text(oni + ".json");
  expect_malformed(oni, "{ not json", "not JSON");
  expect_malformed(oni, "[1, 2]", "\"format\"");
  nlohmann::json j = nlohmann::json::parse(good);
  j["depth_intrinsics"].erase("fx");
  expect_malformed(oni, j.dump(), "\"fx\"");
  j = nlohmann::json::parse(good);
  j["color_registered"] = "no";
  expect_malformed(oni, j.dump(), "color_registered");
  j = nlohmann::json::parse(good);
  j.erase("color_intrinsics");
  expect_malformed(oni, j.dump(), "color_intrinsics");
  j = nlohmann::json::parse(good);
  j["depth_intrinsics"]["width"] = 320;
  expect_malformed(oni, j.dump(), "320x480");
}

TEST(OniSidecar, NoSidecarWhenAskedNotTo) {
  const std::string oni = seven_scenes_oni("nosidecar.oni");
  RangeOptions ro;
  ro.last = 1;
  RangeSource src(open_folder(test::data("7scenes-seq").string()), ro);
  OniWriteOptions o;
  o.sidecar = false;
  write_oni(src, oni, o);  // over the earlier file: its sidecar goes too
  EXPECT_FALSE(fs::exists(oni + ".json"));
  EXPECT_FALSE(fs::exists(oni + ".json.partial"));
}

}  // namespace
}  // namespace ifs
