#include "seedbed/io/h5md.h"

#include "seedbed/core/error.h"
#include "seedbed/core/version.h"

namespace seedbed::io {

void WriteH5mdHeader(Group& file_root, const H5mdHeader& header) {
  if (header.author_name.empty()) {
    Fail(file_root.FileName(), ": /h5md/author: the author name must not be empty");
  }
  if (header.version.size() != 2) {
    Fail(file_root.FileName(), ": /h5md: version must be [major, minor]");
  }
  Group h5md = file_root.CreateGroup("/h5md");
  h5md.SetAttribute("version", std::span<const std::int64_t>(header.version));
  Group author = h5md.CreateGroup("author");
  author.SetAttribute("name", header.author_name);
  if (!header.author_email.empty()) author.SetAttribute("email", header.author_email);
  Group creator = h5md.CreateGroup("creator");
  creator.SetAttribute("name", header.creator_name);
  creator.SetAttribute(
      "version", header.creator_version.empty() ? std::string(kVersion) : header.creator_version);
}

H5mdHeader ReadH5mdHeader(const Group& file_root) {
  const Group h5md = file_root.OpenGroup("/h5md");
  H5mdHeader header;
  header.version = h5md.Attribute<std::vector<std::int64_t>>("version");
  const Group author = h5md.OpenGroup("author");
  header.author_name = author.Attribute<std::string>("name");
  header.author_email = author.HasAttribute("email") ? author.Attribute<std::string>("email") : "";
  const Group creator = h5md.OpenGroup("creator");
  header.creator_name = creator.Attribute<std::string>("name");
  header.creator_version = creator.Attribute<std::string>("version");
  return header;
}

void WriteH5mdBox(Group& particles_group, std::span<const double> edges,
                  const std::vector<std::string>& boundary) {
  const std::string where = particles_group.Path() + "/box";
  if (edges.empty() || edges.size() != boundary.size()) {
    Fail(particles_group.FileName(), ": ", where, ": ", edges.size(), " edges and ",
         boundary.size(), " boundary entries; both must give one value per dimension");
  }
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    if (boundary[i] != "periodic" && boundary[i] != "none") {
      Fail(particles_group.FileName(), ": ", where, ": boundary[", i, "] = '", boundary[i],
           "': must be 'periodic' or 'none'");
    }
    if (!(edges[i] > 0)) {
      Fail(particles_group.FileName(), ": ", where, ": edges[", i, "] = ", edges[i],
           ": must be > 0");
    }
  }
  Group box = particles_group.CreateGroup("box");
  box.SetAttribute("dimension", static_cast<std::int64_t>(edges.size()));
  box.SetAttribute("boundary", boundary, StringLayout::kFixed);
  box.WriteVector("edges", edges).SetAttribute("unit", "m");
}

template <H5Number T>
TimeElement<T>::TimeElement(Group group, Series<std::int64_t> step, Series<double> time,
                            Series<T> value)
    : group_(std::move(group)),
      step_(std::move(step)),
      time_(std::move(time)),
      value_(std::move(value)) {
  frames_ = std::min({step_.Rows(), time_.Rows(), value_.Rows()});
}

template <H5Number T>
TimeElement<T> TimeElement<T>::Create(Group& parent, std::string_view name,
                                      const std::vector<std::size_t>& frame_shape,
                                      const Options& options) {
  Group group = parent.CreateGroup(name);
  auto step = Series<std::int64_t>::Create(group, "step", {}, {.chunk_rows = 1024});
  auto time = Series<double>::Create(group, "time", {}, {.chunk_rows = 1024});
  time.dataset().SetAttribute("unit", options.time_unit);
  auto value =
      Series<T>::Create(group, "value", frame_shape,
                        {.chunk_rows = options.chunk_frames, .gzip_level = options.gzip_level});
  if (!options.unit.empty()) value.dataset().SetAttribute("unit", options.unit);
  return TimeElement(std::move(group), std::move(step), std::move(time), std::move(value));
}

template <H5Number T>
TimeElement<T> TimeElement<T>::Open(const Group& parent, std::string_view name) {
  Group group = parent.OpenGroup(name);
  auto step = Series<std::int64_t>::Open(group, "step");
  auto time = Series<double>::Open(group, "time");
  auto value = Series<T>::Open(group, "value");
  if (!step.RowShape().empty() || !time.RowShape().empty()) {
    Fail(group.FileName(), ": ", group.Path(), ": step and time must be 1-D");
  }
  return TimeElement(std::move(group), std::move(step), std::move(time), std::move(value));
}

template <H5Number T>
void TimeElement<T>::Append(std::int64_t step, double time, std::span<const T> frame) {
  if (frame.size() != value_.RowSize()) {
    Fail(group_.FileName(), ": ", group_.Path(), ": frame of ", frame.size(),
         " values, the element stores ", value_.RowSize(), " per frame");
  }
  if (frames_ > 0) {
    const std::int64_t last = step_.ReadRows(frames_ - 1, 1).front();
    if (step <= last) {
      Fail(group_.FileName(), ": ", group_.Path(), ": step ", step,
           " is not after the last stored step ", last);
    }
  }
  // Bring all three to exactly frames_ rows first (repairs an interrupted append).
  if (step_.Rows() != frames_) step_.Resize(frames_);
  if (time_.Rows() != frames_) time_.Resize(frames_);
  if (value_.Rows() != frames_) value_.Resize(frames_);
  value_.AppendRow(frame);
  time_.Append(time);
  step_.Append(step);
  ++frames_;
}

template <H5Number T>
typename TimeElement<T>::Frame TimeElement<T>::Read(std::size_t index) const {
  if (index >= frames_) {
    Fail(group_.FileName(), ": ", group_.Path(), ": frame ", index, " requested, the element has ",
         frames_);
  }
  Frame frame;
  frame.step = step_.ReadRows(index, 1).front();
  frame.time = time_.ReadRows(index, 1).front();
  frame.value = value_.ReadRows(index, 1);
  return frame;
}

template <H5Number T>
void TimeElement<T>::Truncate(std::size_t frames) {
  if (frames > frames_) {
    Fail(group_.FileName(), ": ", group_.Path(), ": cannot truncate ", frames_, " frames to ",
         frames);
  }
  step_.Resize(frames);
  time_.Resize(frames);
  value_.Resize(frames);
  frames_ = frames;
}

template <H5Number T>
void TimeElement<T>::TruncateAfterStep(std::int64_t step) {
  const std::vector<std::int64_t> steps = Steps();
  std::size_t keep = 0;
  while (keep < steps.size() && steps[keep] <= step) ++keep;
  Truncate(keep);
}

template class TimeElement<double>;
template class TimeElement<std::int64_t>;
template class TimeElement<std::int32_t>;
template class TimeElement<std::uint8_t>;

}  // namespace seedbed::io
