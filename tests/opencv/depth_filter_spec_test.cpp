// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `--depth-filter` specs (parse_depth_filter_spec, depth_filter_spec): the bare names keep the
// defaults, parameters reach the settings and the filter, bad specs say what is wrong.
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/opencv/depth_filters.hpp>

namespace ifs {
namespace {

TEST(DepthFilterSpec, BareNamesKeepTheDefaults) {
  const DepthFilterSettings d;
  EXPECT_EQ(parse_depth_filter_spec("none").kind, DepthFilterKind::kNone);
  const DepthFilterSettings m = parse_depth_filter_spec("Median");
  EXPECT_EQ(m.kind, DepthFilterKind::kMedian);
  EXPECT_EQ(m.median_kernel, d.median_kernel);
  const DepthFilterSettings b = parse_depth_filter_spec("bilateral");
  EXPECT_EQ(b.kind, DepthFilterKind::kBilateral);
  EXPECT_EQ(b.bilateral_diameter, d.bilateral_diameter);
  EXPECT_EQ(b.sigma_depth_m, d.sigma_depth_m);
  EXPECT_EQ(b.sigma_space_px, d.sigma_space_px);
  EXPECT_EQ(depth_filter_spec(m), "median:5");
  EXPECT_EQ(depth_filter_spec(b), "bilateral:5,0.03,2");
  EXPECT_EQ(depth_filter_spec(DepthFilterSettings{}), "none");
}

TEST(DepthFilterSpec, ParametersReachTheSettingsAndReadBack) {
  const DepthFilterSettings m = parse_depth_filter_spec("median:3");
  EXPECT_EQ(m.median_kernel, 3);
  const DepthFilterSettings b = parse_depth_filter_spec("bilateral:7,0.015,1.25");
  EXPECT_EQ(b.bilateral_diameter, 7);
  EXPECT_DOUBLE_EQ(b.sigma_depth_m, 0.015);
  EXPECT_DOUBLE_EQ(b.sigma_space_px, 1.25);
  EXPECT_EQ(depth_filter_spec(b), "bilateral:7,0.015,1.25");
  // Trailing parameters left out keep their defaults.
  const DepthFilterSettings b1 = parse_depth_filter_spec("bilateral:9"), b2 = parse_depth_filter_spec("bilateral:9,0.05");
  EXPECT_EQ(b1.bilateral_diameter, 9);
  EXPECT_EQ(b1.sigma_depth_m, DepthFilterSettings{}.sigma_depth_m);
  EXPECT_EQ(b2.sigma_depth_m, 0.05);
  EXPECT_EQ(b2.sigma_space_px, DepthFilterSettings{}.sigma_space_px);
  // Every spec the writer makes reads back to the same settings, awkward numbers included.
  DepthFilterSettings odd = b;
  odd.sigma_depth_m = 0.1 + 0.2;
  odd.sigma_space_px = 1.0 / 3.0;
  const DepthFilterSettings back = parse_depth_filter_spec(depth_filter_spec(odd));
  EXPECT_EQ(back.sigma_depth_m, odd.sigma_depth_m);
  EXPECT_EQ(back.sigma_space_px, odd.sigma_space_px);
}

TEST(DepthFilterSpec, BadSpecsSayWhatIsWrong) {
  const struct {
    const char* spec;
    const char* says;
  } cases[] = {
      {"gauss", "unknown filter 'gauss'"},
      {"gauss:3", "unknown filter 'gauss'"},
      {"median:4", "odd, 3..15 (got 4)"},
      {"median:17", "odd, 3..15 (got 17)"},
      {"median:3.5", "whole number"},
      {"median:", "'' is not a number"},
      {"median:3,5", "one parameter"},
      {"median: 3", "' 3' is not a number"},
      {"bilateral:5,0.02,1.5,2", "at most three"},
      {"bilateral:5,-0.02,1.5", "depth sigma must be positive"},
      {"bilateral:5,0.02,0", "space sigma must be positive"},
      {"bilateral:5,nan,1", "'nan' is not a number"},
      {"bilateral:5,0.02x,1", "'0.02x' is not a number"},
      {"bilateral:1,0.02,1", "odd, 3..15 (got 1)"},
      {"none:3", "takes no parameters"},
  };
  for (const auto& c : cases) {
    try {
      parse_depth_filter_spec(c.spec);
      ADD_FAILURE() << c.spec << " was accepted";
    } catch (const InvalidArgument& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(std::string("'") + c.spec + "'"), std::string::npos) << m;  // names the spec
      EXPECT_NE(m.find(c.says), std::string::npos) << c.spec << ": " << m;
      EXPECT_NE(m.find("accepted: none, median[:K] or bilateral"), std::string::npos) << m;
    }
  }
}

TEST(DepthFilterSpec, TheParsedParametersAreTheOnesTheFilterApplies) {
  // A step edge of 0.5 m against a ramp: a 3x3 and a 7x7 median differ near the edge, and a
  // bilateral's depth sigma decides whether it smooths the ramp's 4 mm steps.
  Image<std::uint16_t> depth(32, 16);
  for (int v = 0; v < 16; ++v)
    for (int u = 0; u < 32; ++u) depth(u, v) = std::uint16_t(u < 16 ? 2000 + 4 * ((u * 7 + v * 3) % 5) : 2500);
  Frame f;
  f.depth.raw = depth.view();
  f.depth.metres_per_unit = 0.001;
  auto same = [](const Frame& a, const Frame& b) {
    for (int v = 0; v < 16; ++v)
      for (int u = 0; u < 32; ++u)
        if (a.depth.raw.row(v)[u] != b.depth.raw.row(v)[u]) return false;
    return true;
  };
  DepthFilterSettings m3;
  m3.kind = DepthFilterKind::kMedian;
  m3.median_kernel = 3;
  DepthFilterSettings m7 = m3;
  m7.median_kernel = 7;
  EXPECT_TRUE(same(filter_depth(f, parse_depth_filter_spec("median:3")), filter_depth(f, m3)));
  EXPECT_TRUE(same(filter_depth(f, parse_depth_filter_spec("median:7")), filter_depth(f, m7)));
  EXPECT_FALSE(same(filter_depth(f, m3), filter_depth(f, m7)));
  const Frame narrow = filter_depth(f, parse_depth_filter_spec("bilateral:5,0.0005,2"));
  const Frame wide = filter_depth(f, parse_depth_filter_spec("bilateral:5,0.05,2"));
  EXPECT_TRUE(same(narrow, f));  // 0.5 mm: the 4 mm steps are 8 sigma apart, nothing mixes
  EXPECT_FALSE(same(wide, f));
}

}  // namespace
}  // namespace ifs
