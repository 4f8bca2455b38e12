// Particle snapshots of a World in an H5MD-like layout, with an XDMF sidecar for ParaView.
//
//   /particles/spheres/position      time element, frames x M x 3 [m], wrapped into the
//                                    periodic box (what one sees)
//   /particles/spheres/velocity      frames x M x 3 [m/s] (of the sphere centre)
//   /particles/spheres/speed         frames x M [m/s]
//   /particles/spheres/radius        M [m];  clump_type, clump_id: M (per sphere)
//   /particles/clumps/position       frames x N x 3 (unwrapped), orientation frames x N x 4
//                                    (w, x, y, z), velocity, angular_velocity; type, scale,
//                                    material, id: N
//   /particles/spheres/box           H5MD box (edges, boundary)
//
// An H5MD element has a fixed particle count. When clumps are added or removed, the following
// frames go to new groups spheres_1, clumps_1, ...; the one sidecar <name>.xdmf holds the frames
// of every group in time order, each with its own sphere count (a pluviated bed plays from the
// first rain to the settled bed). ParaView: open <name>.xdmf, representation "Point Gaussian",
// scale by "radius", colour by "speed" or "clump_type".
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "seedbed/dynamics/world.h"
#include "seedbed/io/h5.h"
#include "seedbed/io/h5md.h"

namespace seedbed::io {

class SnapshotWriter {
 public:
  // Writes into `file` (kept open by the caller); `xdmf_base` is the sidecar path without
  // ".xdmf". With `resume` the existing elements are reopened and frames after `resume_step`
  // dropped (restart from a checkpoint).
  SnapshotWriter(H5File& file, std::string xdmf_base, bool resume = false,
                 std::int64_t resume_step = 0);
  ~SnapshotWriter();

  // Appends a frame; false (and nothing written) while the world has no spheres.
  bool Write(const dynamics::World& world);
  std::size_t frames() const { return frames_; }
  // Writes the sidecar for everything written so far.
  void WriteSidecars();

 private:
  struct Segment;
  void StartSegment(const dynamics::World& world);

  H5File& file_;
  std::string xdmf_base_;
  std::vector<std::unique_ptr<Segment>> segments_;
  std::size_t frames_ = 0;
};

}  // namespace seedbed::io
