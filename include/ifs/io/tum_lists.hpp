// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// TUM RGB-D image lists (rgb.txt, depth.txt) and their RGB-depth association, exactly as the
// benchmark's associate.py does it. Header only, standard library only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <istream>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/io/line_reader.hpp>
#include <ifs/io/tum_io.hpp>

namespace ifs {

/// One line of a TUM image list: "timestamp path".
struct TumListEntry {
  double timestamp_s = 0.0;
  std::string path;      ///< as written in the list (relative to the list's folder)
  std::size_t line = 0;  ///< 1-based line number in the list
};

/// Parses a TUM image list (rgb.txt, depth.txt): one "timestamp path" per line, fields
/// separated by spaces, tabs or commas; lines starting with '#' and blank lines are skipped.
/// The first non-comment line may be a header without its '#' (some copies of fr1/xyz have a
/// bare "timestamp filename" line): it is skipped when its first field is not a number.
/// Throws InputError naming `name` and the line for any later line that is not exactly
/// "timestamp path" with a finite timestamp, and for a timestamp not greater than the one
/// before it (the lists are in time order; associate.py would silently merge duplicates).
inline std::vector<TumListEntry> parse_tum_list(std::istream& in, const std::string& name) {
  std::vector<TumListEntry> out;
  LineReader lines(in);
  bool header_allowed = true;
  for (std::string line; lines.next(line);) {
    const std::size_t lineno = lines.line_number();
    const std::vector<std::string> f = detail::split_fields(line);
    if (f.empty()) throw InputError(name, "a line of separators only (expected 'timestamp path')", lineno);
    double t = 0.0;
    const bool numeric = detail::parse_double(f[0], t);
    if (!numeric && header_allowed) {
      header_allowed = false;
      continue;
    }
    header_allowed = false;
    if (!numeric) throw InputError(name, "timestamp is not a number: '" + excerpt(f[0]) + "'", lineno);
    if (f.size() == 1) throw InputError(name, "line has a timestamp but no image path", lineno);
    if (f.size() != 2)
      throw InputError(name, "expected 2 fields 'timestamp path', found " + std::to_string(f.size()), lineno);
    if (!out.empty() && !(t > out.back().timestamp_s))
      throw InputError(name,
                       "timestamp " + excerpt(f[0]) + " is not after the previous one (line " +
                           std::to_string(out.back().line) + ")",
                       lineno);
    out.push_back({t, f[1], lineno});
  }
  return out;
}

/// Reads a TUM image list file; see parse_tum_list. Throws InputError when it cannot be opened.
inline std::vector<TumListEntry> read_tum_list(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open image list");
  return parse_tum_list(in, path);
}

/// Associates two timestamp lists one-to-one as TUM's associate.py does: every pair with
/// |a - (b + offset_s)| < max_difference_s is a candidate; candidates are taken in order of
/// increasing difference (ties by a, then b) while both ends are still free. Returns index
/// pairs (into `a`, into `b`) sorted by a's timestamp. The lists need not be sorted; equal
/// timestamps within a list are treated as distinct entries. O((n + m) log + candidates).
inline std::vector<std::pair<std::size_t, std::size_t>> associate_tum(const std::vector<double>& a,
                                                                      const std::vector<double>& b,
                                                                      double max_difference_s = 0.02,
                                                                      double offset_s = 0.0) {
  std::vector<std::size_t> ia(a.size()), ib(b.size());
  for (std::size_t i = 0; i < ia.size(); ++i) ia[i] = i;
  for (std::size_t i = 0; i < ib.size(); ++i) ib[i] = i;
  std::stable_sort(ia.begin(), ia.end(), [&](std::size_t x, std::size_t y) { return a[x] < a[y]; });
  std::stable_sort(ib.begin(), ib.end(), [&](std::size_t x, std::size_t y) { return b[x] < b[y]; });

  // Candidates: for each a, the b's whose shifted time lies within the window (a sliding range
  // over b sorted by time; the exact test below decides, the window only bounds the scan).
  std::vector<std::tuple<double, std::size_t, std::size_t>> cand;  // diff, a index, b index
  // The window is widened by a few ulps of the timestamps so rounding never drops a candidate.
  std::size_t lo = 0;
  for (std::size_t x : ia) {
    const double slack = 8.0 * std::numeric_limits<double>::epsilon() *
                         (std::abs(a[x]) + std::abs(offset_s) + std::abs(max_difference_s));
    while (lo < ib.size() && b[ib[lo]] + offset_s < a[x] - max_difference_s - slack) ++lo;
    for (std::size_t k = lo; k < ib.size(); ++k) {
      const double bt = b[ib[k]] + offset_s;
      if (bt > a[x] + max_difference_s + slack) break;
      const double d = std::abs(a[x] - bt);
      if (d < max_difference_s) cand.emplace_back(d, x, ib[k]);
    }
  }
  // associate.py sorts (diff, a, b) tuples: ties by the timestamps themselves.
  std::sort(cand.begin(), cand.end(), [&](const auto& p, const auto& q) {
    if (std::get<0>(p) != std::get<0>(q)) return std::get<0>(p) < std::get<0>(q);
    if (a[std::get<1>(p)] != a[std::get<1>(q)]) return a[std::get<1>(p)] < a[std::get<1>(q)];
    if (b[std::get<2>(p)] != b[std::get<2>(q)]) return b[std::get<2>(p)] < b[std::get<2>(q)];
    return std::make_pair(std::get<1>(p), std::get<2>(p)) < std::make_pair(std::get<1>(q), std::get<2>(q));
  });
  std::vector<char> used_a(a.size(), 0), used_b(b.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const auto& [d, x, y] : cand) {
    (void)d;
    if (used_a[x] || used_b[y]) continue;
    used_a[x] = used_b[y] = 1;
    out.emplace_back(x, y);
  }
  std::sort(out.begin(), out.end(), [&](const auto& p, const auto& q) {
    if (a[p.first] != a[q.first]) return a[p.first] < a[q.first];
    return p.first < q.first;
  });
  return out;
}

/// Associates two parsed TUM lists (rgb, depth); see associate_tum.
inline std::vector<std::pair<std::size_t, std::size_t>> associate_tum_lists(
    const std::vector<TumListEntry>& rgb, const std::vector<TumListEntry>& depth,
    double max_difference_s = 0.02) {
  std::vector<double> a, b;
  a.reserve(rgb.size());
  b.reserve(depth.size());
  for (const auto& e : rgb) a.push_back(e.timestamp_s);
  for (const auto& e : depth) b.push_back(e.timestamp_s);
  return associate_tum(a, b, max_difference_s);
}

}  // namespace ifs
