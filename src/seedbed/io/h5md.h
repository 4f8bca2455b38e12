// H5MD-like particle output (H5MD 1.1, https://www.nongnu.org/h5md/h5md.html): the root `h5md`
// group naming the file's author and creator, the `box` of a particles group, and
// time-dependent elements
//
//   <parent>/<name>/step   int64,  shape (frames)          extendible
//   <parent>/<name>/time   double, shape (frames)          extendible, attribute unit
//   <parent>/<name>/value  T,      shape (frames, N, k...) extendible, attribute unit
//
// for example /particles/clumps/position/{step,time,value} with value frames x N x 3.
//
// Fixed shape per element: every frame of an element has the same shape (N particles). A run
// whose particle count changes starts a new element (e.g. "position_1"); this keeps frames
// addressable by a plain hyperslab, which is what the XDMF sidecar (io/xdmf.h) and h5py readers
// rely on.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "seedbed/io/h5.h"

namespace seedbed::io {

struct H5mdHeader {
  std::vector<std::int64_t> version{1, 1};
  std::string author_name{};
  std::string author_email{};  // optional; omitted when empty
  std::string creator_name = "seedbed";
  std::string creator_version{};  // filled with seedbed::kVersion by WriteH5mdHeader when empty
};

// Writes /h5md with attribute version [1, 1] and subgroups author (name[, email]) and creator
// (name, version). Error if /h5md exists or author_name is empty.
void WriteH5mdHeader(Group& file_root, const H5mdHeader& header);
H5mdHeader ReadH5mdHeader(const Group& file_root);

// Writes <particles_group>/box: attributes dimension (int) and boundary ("periodic" or "none"
// per axis, fixed-length strings as H5MD requires) and the dataset edges [m] (box lengths).
void WriteH5mdBox(Group& particles_group, std::span<const double> edges,
                  const std::vector<std::string>& boundary);

template <H5Number T>
class TimeElement {
 public:
  struct Options {
    std::string unit{};            // of `value` (e.g. "m", "m s-1"); no attribute when empty
    std::string time_unit = "s";   // of `time`
    std::size_t chunk_frames = 0;  // frames per chunk of `value`; 0 = about 64 KiB per chunk
    int gzip_level = 0;            // compression of `value` chunks
  };

  // Creates <parent>/<name> with empty step/time/value; every frame has shape `frame_shape`.
  static TimeElement Create(Group& parent, std::string_view name,
                            const std::vector<std::size_t>& frame_shape, const Options& options);
  static TimeElement Create(Group& parent, std::string_view name,
                            const std::vector<std::size_t>& frame_shape) {
    return Create(parent, name, frame_shape, Options{});
  }
  // Opens an existing element to read it or to append after a restart. If an interrupted write
  // left step/time/value with different lengths, Frames() is the shortest and the next Append
  // overwrites the partial frame.
  static TimeElement Open(const Group& parent, std::string_view name);

  std::size_t Frames() const { return frames_; }
  const std::vector<std::size_t>& FrameShape() const { return value_.RowShape(); }
  const Group& group() const { return group_; }

  // `frame` holds the product of FrameShape() values. Steps must increase strictly.
  void Append(std::int64_t step, double time, std::span<const T> frame);

  struct Frame {
    std::int64_t step = 0;
    double time = 0;
    std::vector<T> value;
  };
  Frame Read(std::size_t index) const;
  std::vector<std::int64_t> Steps() const { return step_.ReadRows(0, frames_); }
  std::vector<double> Times() const { return time_.ReadRows(0, frames_); }

  // Keeps the first `frames` frames.
  void Truncate(std::size_t frames);
  // Drops every frame whose step is after `step` (restart from a checkpoint taken at `step`).
  void TruncateAfterStep(std::int64_t step);

 private:
  TimeElement(Group group, Series<std::int64_t> step, Series<double> time, Series<T> value);

  Group group_;
  Series<std::int64_t> step_;
  Series<double> time_;
  Series<T> value_;
  std::size_t frames_ = 0;
};

}  // namespace seedbed::io
