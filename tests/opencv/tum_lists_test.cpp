// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// TUM image lists and their association (ifs/io/tum_lists.hpp), on the real fr1/xyz lists.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/io/tum_lists.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

// An independent reading of a list, as associate.py's read_file_list does it: drop '#' lines,
// keep lines whose first field parses as a number and that have a second field.
std::vector<double> python_style_times(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<double> t;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::string a, b;
    if (!(ss >> a >> b)) continue;
    try {
      std::size_t used = 0;
      const double x = std::stod(a, &used);
      if (used == a.size()) t.push_back(x);
    } catch (const std::exception&) {
    }
  }
  return t;
}

// associate.py, literally: all candidate pairs, sorted (diff, a, b), greedy, O(n m).
std::vector<std::pair<double, double>> python_style_associate(const std::vector<double>& a,
                                                              const std::vector<double>& b) {
  std::vector<std::tuple<double, double, double>> cand;
  for (double x : a)
    for (double y : b)
      if (std::abs(x - y) < 0.02) cand.emplace_back(std::abs(x - y), x, y);
  std::sort(cand.begin(), cand.end());
  std::set<double> fa(a.begin(), a.end()), fb(b.begin(), b.end());
  std::vector<std::pair<double, double>> out;
  for (const auto& [d, x, y] : cand) {
    (void)d;
    if (fa.count(x) && fb.count(y)) {
      fa.erase(x);
      fb.erase(y);
      out.emplace_back(x, y);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(TumLists, RealFr1XyzListsParseAndAssociateLikeAssociatePy) {
  const std::string rgb_path = test::data("tum-trajectories/rgb.txt").string();
  const std::string depth_path = test::data("tum-trajectories/depth.txt").string();
  const auto rgb = read_tum_list(rgb_path);
  const auto depth = read_tum_list(depth_path);
  // SOURCE-lists.txt: 798 entries each; the bare "timestamp filename" header is skipped.
  ASSERT_EQ(rgb.size(), 798u);
  ASSERT_EQ(depth.size(), 798u);
  EXPECT_EQ(rgb.front().line, 4u);
  EXPECT_EQ(rgb.front().path, "rgb/1305031102.175304.png");
  EXPECT_DOUBLE_EQ(rgb.front().timestamp_s, 1305031102.175304);
  EXPECT_EQ(depth.front().path, "depth/1305031102.160407.png");

  const std::vector<double> ra = python_style_times(rgb_path), da = python_style_times(depth_path);
  ASSERT_EQ(ra.size(), rgb.size());
  ASSERT_EQ(da.size(), depth.size());
  const auto expected = python_style_associate(ra, da);
  const auto pairs = associate_tum_lists(rgb, depth);
  ASSERT_EQ(pairs.size(), expected.size());
  EXPECT_EQ(pairs.size(), 792u);  // SOURCE-lists.txt: rgb-depth-synced.txt has 792 pairs
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_DOUBLE_EQ(rgb[pairs[i].first].timestamp_s, expected[i].first) << i;
    EXPECT_DOUBLE_EQ(depth[pairs[i].second].timestamp_s, expected[i].second) << i;
  }
}

TEST(TumLists, AssociationIsGreedyOneToOneNotNearestNeighbour) {
  // depth 1.010 is the nearest to both rgb 1.000 and rgb 1.012; the closer pair (1.012, 1.010)
  // takes it, rgb 1.012 is then used up, so depth 1.025 stays unmatched and rgb 1.000 too.
  const auto g = associate_tum({1.000, 1.012}, {1.010, 1.025});
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0], (std::pair<std::size_t, std::size_t>{1, 0}));
  // The threshold is strict, on |a - b|.
  const auto th = associate_tum({2.0, 3.0}, {2.0199, 3.0201});
  ASSERT_EQ(th.size(), 1u);
  EXPECT_EQ(th[0], (std::pair<std::size_t, std::size_t>{0, 0}));
  EXPECT_TRUE(associate_tum({1.0}, {1.03}).empty());
  EXPECT_TRUE(associate_tum({}, {1.0}).empty());
  // Ties in the difference (exact binary values) go to the smaller timestamp first.
  const auto t = associate_tum({1.0, 1.5}, {1.25}, 0.5);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].first, 0u);
  // Unsorted input: pairs still come in a's time order.
  const auto u = associate_tum({3.0, 1.0, 2.0}, {2.001, 1.001, 3.001});
  ASSERT_EQ(u.size(), 3u);
  EXPECT_EQ(u[0], (std::pair<std::size_t, std::size_t>{1, 1}));
  EXPECT_EQ(u[1], (std::pair<std::size_t, std::size_t>{2, 0}));
  EXPECT_EQ(u[2], (std::pair<std::size_t, std::size_t>{0, 2}));
}

TEST(TumLists, ParsingRules) {
  std::stringstream ok("# comment\n\ntimestamp filename\n1.0 rgb/1.png\n 2.0\trgb/2.png\r\n3,rgb/3.png\n");
  const auto e = parse_tum_list(ok, "mem");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[1].path, "rgb/2.png");
  EXPECT_EQ(e[2].line, 6u);

  auto expect_error = [](const std::string& text, std::size_t line, const std::string& msg) {
    std::stringstream ss(text);
    try {
      parse_tum_list(ss, "list.txt");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const InputError& err) {
      EXPECT_EQ(err.path(), "list.txt");
      EXPECT_EQ(err.line(), line) << err.what();
      EXPECT_NE(err.message().find(msg), std::string::npos) << err.what();
    }
  };
  expect_error("1.0 a.png\n2.0\n", 2, "no image path");
  expect_error("1.0 a.png\nfoo b.png\n", 2, "not a number");
  expect_error("header\nheader2 x\n", 2, "not a number");  // only one bare header line
  expect_error("1.0 a.png\n0.5 b.png\n", 2, "not after the previous one");
  expect_error("1.0 a.png\n1.0 b.png\n", 2, "not after the previous one");
  expect_error("1.0 a.png extra\n", 1, "expected 2 fields");
  expect_error("1.0 a.png\nnan b.png\n", 2, "not a number");
}

}  // namespace
}  // namespace ifs
