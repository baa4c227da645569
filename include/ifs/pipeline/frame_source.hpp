// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The FrameSource seam in its run-time polymorphic form, and the decorator base.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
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
