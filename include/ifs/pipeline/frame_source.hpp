// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The FrameSource seam in its run-time polymorphic form, and the decorator base.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <utility>

#include <ifs/core/error.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/trajectory.hpp>


namespace ifs {

/// The run-time polymorphic FrameSource (the contract, stated once, is in
/// pipeline/contracts.hpp): the CLI, make_pipeline and the decorators use it; the pipeline
/// accepts any type that satisfies the contract, polymorphic or not. next() throws InputError
/// for a frame that cannot be read (a missing or corrupt image); frames come in order of
/// non-decreasing timestamp.
/// A frame taken from its source but not decoded yet: calling it decodes the frame (once, on
/// any thread; it throws InputError where next() would have). See FrameSource::next_deferred.
using DeferredFrame = std::function<Frame()>;

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::optional<Frame> next() = 0;
  /// The next frame as a DeferredFrame: sources whose frames decode apart from the source's own
  /// state (the image folders) return the decoding itself, so that a caller can decode frames
  /// concurrently, and a frame whose DeferredFrame is never called is never read (RangeSource
  /// skips frames this way). The default reads the frame now, with next(). A source's
  /// DeferredFrames may refer to it: call them before the source is destroyed.
  virtual std::optional<DeferredFrame> next_deferred() {
    std::optional<Frame> f = next();
    if (!f) return std::nullopt;
    return DeferredFrame([frame = std::make_shared<const Frame>(std::move(*f))] { return *frame; });
  }
  virtual std::optional<std::size_t> size() const { return std::nullopt; }
  virtual const Trajectory* ground_truth() const { return nullptr; }
  virtual std::string kind() const = 0;
  /// Nominal frame rate [Hz], 0 when unknown.
  virtual double fps() const { return 0.0; }
  /// What the source assumed or left out that its user should know, one sentence each: default
  /// intrinsics taken, frames dropped, gaps in the numbering. The CLI prints them ("ifs: note:")
  /// and run.json records them.
  virtual std::vector<std::string> notes() const { return {}; }
};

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
  std::vector<std::string> notes() const override { return inner_->notes(); }
  FrameSource& inner() noexcept { return *inner_; }
  const FrameSource& inner() const noexcept { return *inner_; }

 private:
  std::unique_ptr<FrameSource> inner_;
};

/// A decorator that changes each frame on its own, from the frame alone (apply() keeps no
/// state between frames and is safe to call concurrently): its frames are deferred as the
/// inner source's are, so that they can be decoded and changed concurrently.
class FrameTransform : public SourceDecorator {
 public:
  using SourceDecorator::SourceDecorator;
  std::optional<Frame> next() override {
    std::optional<Frame> f = inner().next();
    if (!f) return f;
    return apply(std::move(*f));
  }
  std::optional<DeferredFrame> next_deferred() override {
    std::optional<DeferredFrame> d = inner().next_deferred();
    if (!d) return std::nullopt;
    return DeferredFrame([this, inner = std::move(*d)] { return apply(inner()); });
  }

 protected:
  virtual Frame apply(Frame f) const = 0;
};

}  // namespace ifs
