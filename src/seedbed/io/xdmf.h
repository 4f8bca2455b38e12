// XDMF 3 sidecar for ParaView: describes the particle snapshots of an H5MD-like file (io/h5md.h)
// as a temporal collection of Polyvertex grids. The heavy data stays in the .h5 file; each frame
// of the .xdmf selects frame i of the frames x N x 3 position `value` dataset by an HDF5
// hyperslab, and attaches per-particle attributes.
//
// Open the .xdmf in ParaView with the "XDMF Reader" (the Xdmf2-based one; ParaView asks which
// reader to use); show the points with the Point Gaussian representation scaled by the `radius`
// array to see spheres. ParaView 5.11's "Xdmf3ReaderS/T" do not read the hyperslab DataItems and
// show no points.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "seedbed/io/h5.h"

namespace seedbed::io {

struct XdmfAttribute {
  std::string name{};  // array name shown in ParaView ("radius", "velocity", "speed", "type")
  // Either an H5MD time-dependent element (a group with step/time/value, value frames x N or
  // frames x N x k, with the same steps as the positions) or a plain dataset of N or N x k values
  // shared by all frames (e.g. a radius that never changes).
  std::string h5_path{};
};

struct XdmfParticles {
  std::string grid_name = "particles";
  std::string position{};  // time-dependent element with value frames x N x 3 [m]
  std::vector<XdmfAttribute> attributes{};
};

// Writes `xdmf_path` (atomically) for the open file `h5`. Dimensions, frame times and number
// types are read from `h5`; the .xdmf refers to the HDF5 file by its path relative to the .xdmf's
// directory, so keep the two side by side. The attribute kind follows the last dimension:
// scalar (N or N x 1), Vector (N x 3), Tensor6 (N x 6), Tensor (N x 9), otherwise Matrix.
// Error naming the offending dataset if shapes, particle counts or steps disagree.
void WriteXdmf(const std::string& xdmf_path, const H5File& h5, const XdmfParticles& spec);

// The same for a run whose particle count changes: one temporal collection (named after the
// first segment's grid) holding the frames of every segment in order, each frame with its own
// particle count, so that ParaView plays the whole run from one file. Segments without frames
// are left out; a segment whose first frame is not later than the previous one's last is an
// error.
void WriteXdmf(const std::string& xdmf_path, const H5File& h5,
               std::span<const XdmfParticles> segments);

}  // namespace seedbed::io
