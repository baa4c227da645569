// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <ifs/core/error.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/trajectory.hpp>

#if __cplusplus >= 202002L && __has_include(<concepts>)
#include <concepts>
#define IFS_HAS_CONCEPTS 1
#endif

namespace ifs {

/// The FrameSource contract (any type used as a pipeline's Source provides these):
///
///   std::optional<Frame> next();                   // required: the next frame, nullopt at the end
///   std::optional<std::size_t> size() const;       // required: frames this source yields, when known
///   const Trajectory* ground_truth() const;        // required: T_world_camera by timestamp, or nullptr
///   std::string kind() const;                      // optional: a short name ("7scenes", "tum", "oni")
///
/// next() throws InputError for a frame that cannot be read (a missing or corrupt image).
/// Frames come in order of non-decreasing timestamp.
///
/// FrameSource is the run-time polymorphic form used by the CLI and by decorators; the
/// pipeline accepts any type satisfying the contract, polymorphic or not.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::optional<Frame> next() = 0;
  virtual std::optional<std::size_t> size() const { return std::nullopt; }
  virtual const Trajectory* ground_truth() const { return nullptr; }
  virtual std::string kind() const = 0;
  /// Nominal frame rate [Hz], 0 when unknown.
  virtual double fps() const { return 0.0; }
};

#ifdef IFS_HAS_CONCEPTS
template <class S>
concept FrameSourceLike = requires(S s, const S cs) {
  { s.next() } -> std::same_as<std::optional<Frame>>;
  { cs.size() } -> std::convertible_to<std::optional<std::size_t>>;
  { cs.ground_truth() } -> std::convertible_to<const Trajectory*>;
};
static_assert(FrameSourceLike<FrameSource>);
#endif

/// A source that forwards to another one it owns. Decorators derive from it.
class SourceDecorator : public FrameSource {
 public:
  explicit SourceDecorator(std::unique_ptr<FrameSource> inner) : inner_(std::move(inner)) {
    if (!inner_) throw InvalidArgument("SourceDecorator: inner source is null");
  }
  std::optional<Frame> next() override { return inner_->next(); }
  std::optional<std::size_t> size() const override { return inner_->size(); }
  const Trajectory* ground_truth() const override { return inner_->ground_truth(); }
  std::string kind() const override { return inner_->kind(); }
  double fps() const override { return inner_->fps(); }
  FrameSource& inner() noexcept { return *inner_; }
  const FrameSource& inner() const noexcept { return *inner_; }

 private:
  std::unique_ptr<FrameSource> inner_;
};

}  // namespace ifs
