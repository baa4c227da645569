// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// FrameSourceConformance: the FrameSource contract (pipeline/contracts.hpp) checked by reading a source to its end.
//
//   INSTANTIATE_TYPED_TEST_SUITE_P(Mine, FrameSourceConformance, ::testing::Types<MySourceSetup>);
//
// Sources are rarely default constructible: enrol a setup struct (setup.hpp) whose make()
// opens one (`using policy_type = std::unique_ptr<ifs::FrameSource>;` is fine: the suite reads
// through raw and smart pointers, as the pipeline does). Checked: timestamps do not decrease;
// every frame has color or depth; size(), where known, is the number of frames read and does
// not change while reading; once next() gave nullopt it keeps giving nullopt.
//
// Optional setup hooks:
//   static constexpr std::size_t max_frames;   read at most this many (default 100000); a
//                                              source not exhausted by then skips the size check
//   static constexpr std::size_t min_frames;   fewer frames read fails (default 1)
#pragma once

#include <cstddef>
#include <optional>
#include <type_traits>
#include <utility>

#include <gtest/gtest.h>

#include <ifs/core/frame.hpp>
#include <ifs/pipeline/contracts.hpp>
#include <ifs/testing/setup.hpp>

namespace ifs::testing {

namespace detail {
template <class T> using deref_t = decltype(*std::declval<T&>());
}  // namespace detail

/// The source behind a raw or smart pointer, or the source itself.
template <class T>
auto& source_of(T& s) {
  if constexpr (std::is_pointer_v<T> || !std::is_same_v<traits::detected_t<detail::deref_t, T>, traits::detail::Nonesuch>)
    return *s;
  else
    return s;
}
template <class T>
using source_t = std::remove_reference_t<decltype(source_of(std::declval<T&>()))>;

}  // namespace ifs::testing

template <class P>
class FrameSourceConformance : public ::testing::Test {
 public:
  using Policy = ifs::testing::policy_t<P>;
  using Source = ifs::testing::source_t<Policy>;
  static_assert(ifs::traits::check_frame_source<Source>());
  static Policy make() { return ifs::testing::make<P>(); }
  static std::size_t max_frames() { return IFS_TESTING_SETUP_VALUE(P, max_frames, std::size_t(100000)); }
  static std::size_t min_frames() { return IFS_TESTING_SETUP_VALUE(P, min_frames, std::size_t(1)); }
};
TYPED_TEST_SUITE_P(FrameSourceConformance);

TYPED_TEST_P(FrameSourceConformance, TimestampsDoNotDecrease) {
  auto holder = TestFixture::make();
  auto& source = ifs::testing::source_of(holder);
  std::optional<double> last;
  std::size_t n = 0;
  for (; n < TestFixture::max_frames(); ++n) {
    std::optional<ifs::Frame> f = source.next();
    if (!f) break;
    EXPECT_FALSE(f->color.empty() && f->depth.empty()) << "frame " << n << " (index " << f->index << ") has no image";
    if (last) {
      ASSERT_GE(f->timestamp_s, *last) << "frame " << n << " (index " << f->index << ") goes back in time";
    }
    last = f->timestamp_s;
  }
  EXPECT_GE(n, TestFixture::min_frames()) << "too few frames";
}

TYPED_TEST_P(FrameSourceConformance, SizeIsTheNumberOfFrames) {
  auto holder = TestFixture::make();
  auto& source = ifs::testing::source_of(holder);
  const std::optional<std::size_t> before = source.size();
  std::size_t n = 0;
  bool exhausted = false;
  for (; n < TestFixture::max_frames(); ++n)
    if (!source.next()) {
      exhausted = true;
      break;
    }
  const std::optional<std::size_t> after = source.size();
  EXPECT_EQ(before, after) << "size() changed while reading";
  if (!before || !exhausted) return;
  EXPECT_EQ(*before, n) << "size() says " << *before << ", the source yields " << n;
}

TYPED_TEST_P(FrameSourceConformance, TheEndStaysTheEnd) {
  auto holder = TestFixture::make();
  auto& source = ifs::testing::source_of(holder);
  std::size_t n = 0;
  while (n < TestFixture::max_frames() && source.next()) ++n;
  if (n == TestFixture::max_frames()) GTEST_SKIP() << "not exhausted within max_frames";
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(source.next().has_value()) << "a frame after the end (call " << k + 1 << ")";
}

REGISTER_TYPED_TEST_SUITE_P(FrameSourceConformance, TimestampsDoNotDecrease, SizeIsTheNumberOfFrames, TheEndStaysTheEnd);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(FrameSourceConformance);
