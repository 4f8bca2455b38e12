#include "seedbed/io/xdmf.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>

#include "seedbed/core/error.h"
#include "seedbed/io/atomic_file.h"

namespace seedbed::io {

namespace fs = std::filesystem;

namespace {

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string NumberAttributes(const Dataset& d) {
  const ElementType t = d.Type();
  switch (t.type_class) {
    case ElementType::Class::kFloat:
      return StrCat("NumberType=\"Float\" Precision=\"", t.size, "\"");
    case ElementType::Class::kInteger:
      if (t.size == 1)
        return t.is_signed ? "NumberType=\"Char\" Precision=\"1\""
                           : "NumberType=\"UChar\" Precision=\"1\"";
      return StrCat("NumberType=\"", t.is_signed ? "Int" : "UInt", "\" Precision=\"", t.size, "\"");
    default:
      Fail(d.FileName(), ": ", d.Path(), ": is not numeric; XDMF cannot show it");
  }
}

std::string Dims(const std::vector<std::size_t>& shape) {
  std::string out;
  for (std::size_t i = 0; i < shape.size(); ++i) out += StrCat(i ? " " : "", shape[i]);
  return out;
}

std::string FormatTime(double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

// One data source: frame i of a time-dependent `value`, or a whole static dataset.
struct Source {
  std::string name;
  std::string path;  // dataset path in the file
  bool per_frame = false;
  std::vector<std::size_t> item_shape;  // shape of one frame's data (N or N x k)
  std::string number;                   // NumberType/Precision attributes
  std::vector<std::size_t> full_shape;  // dataset shape
};

Source Describe(const H5File& h5, const std::string& name, const std::string& path,
                std::size_t frames, const std::vector<std::int64_t>& steps) {
  Source s;
  s.name = name;
  if (h5.IsGroup(path)) {
    const Group element = h5.OpenGroup(path);
    if (!element.IsDataset("value")) {
      Fail(h5.FileName(), ": ", element.Path(), ": not a time-dependent element (no value)");
    }
    const Dataset value = element.OpenDataset("value");
    s.path = value.Path();
    s.full_shape = value.Shape();
    if (s.full_shape.size() < 2) {
      Fail(h5.FileName(), ": ", s.path, ": expected frames x N [x k], found rank ",
           s.full_shape.size());
    }
    const auto own_steps = element.ReadVector<std::int64_t>("step");
    if (own_steps.size() < frames || s.full_shape[0] < frames ||
        !std::equal(steps.begin(), steps.end(), own_steps.begin())) {
      Fail(h5.FileName(), ": ", element.Path(), ": its steps differ from the positions' steps");
    }
    s.per_frame = true;
    s.item_shape.assign(s.full_shape.begin() + 1, s.full_shape.end());
    s.number = NumberAttributes(value);
  } else {
    const Dataset d = h5.OpenDataset(path);
    s.path = d.Path();
    s.full_shape = d.Shape();
    s.item_shape = s.full_shape;
    s.number = NumberAttributes(d);
  }
  return s;
}

std::string DataItem(const Source& s, std::size_t frame, const std::string& h5_ref,
                     const std::string& indent) {
  std::ostringstream out;
  const std::string dims = Dims(s.item_shape);
  if (!s.per_frame) {
    out << indent << "<DataItem Dimensions=\"" << dims << "\" " << s.number << " Format=\"HDF\">"
        << Escape(h5_ref) << ":" << Escape(s.path) << "</DataItem>\n";
    return out.str();
  }
  const std::size_t rank = s.full_shape.size();
  std::string start = StrCat(frame), stride = "1", count = "1";
  for (std::size_t i = 1; i < rank; ++i) {
    start += " 0";
    stride += " 1";
    count += StrCat(" ", s.full_shape[i]);
  }
  out << indent << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << dims
      << "\" Type=\"HyperSlab\">\n";
  out << indent << "  <DataItem Dimensions=\"3 " << rank << "\" NumberType=\"Int\" Format=\"XML\">"
      << start << "  " << stride << "  " << count << "</DataItem>\n";
  out << indent << "  <DataItem Dimensions=\"" << Dims(s.full_shape) << "\" " << s.number
      << " Format=\"HDF\">" << Escape(h5_ref) << ":" << Escape(s.path) << "</DataItem>\n";
  out << indent << "</DataItem>\n";
  return out.str();
}

std::string AttributeType(const Source& s) {
  const std::size_t k = s.item_shape.size() == 1 ? 1 : s.item_shape.back();
  if (s.item_shape.size() > 2) {
    Fail(s.path, ": per-particle data must be N or N x k, found ", Dims(s.item_shape));
  }
  switch (k) {
    case 1:
      return "Scalar";
    case 3:
      return "Vector";
    case 6:
      return "Tensor6";
    case 9:
      return "Tensor";
    default:
      return "Matrix";
  }
}

// One segment's frames, checked against the file.
struct Prepared {
  std::string grid_name;
  std::vector<double> times;
  std::vector<std::int64_t> steps;
  std::size_t frames = 0;
  std::size_t n = 0;  // particles
  Source geometry;
  std::vector<Source> attributes;
};

Prepared Prepare(const H5File& h5, const XdmfParticles& spec) {
  if (!h5.IsGroup(spec.position)) {
    Fail(h5.FileName(), ": ", spec.position, ": position element not found");
  }
  Prepared p;
  p.grid_name = spec.grid_name;
  const Group position = h5.OpenGroup(spec.position);
  p.times = position.ReadVector<double>("time");
  p.steps = position.ReadVector<std::int64_t>("step");
  if (!position.IsDataset("value")) {
    Fail(h5.FileName(), ": ", position.Path(), ": not a time-dependent element (no value)");
  }
  const auto value_shape = position.OpenDataset("value").Shape();
  p.frames = std::min({p.times.size(), p.steps.size(), value_shape.empty() ? 0 : value_shape[0]});
  p.times.resize(p.frames);
  p.steps.resize(p.frames);
  p.geometry = Describe(h5, "position", spec.position, p.frames, p.steps);
  if (p.geometry.item_shape.size() != 2 || p.geometry.item_shape[1] != 3) {
    Fail(h5.FileName(), ": ", p.geometry.path, ": positions must be frames x N x 3, found ",
         Dims(p.geometry.full_shape));
  }
  p.n = p.geometry.item_shape[0];
  for (const auto& a : spec.attributes) {
    if (a.name.empty()) Fail(h5.FileName(), ": ", a.h5_path, ": XDMF attribute without a name");
    Source s = Describe(h5, a.name, a.h5_path, p.frames, p.steps);
    if (s.item_shape.empty() || s.item_shape[0] != p.n) {
      Fail(h5.FileName(), ": ", s.path, ": attribute '", a.name, "' has shape ", Dims(s.item_shape),
           ", expected ", p.n, " particles");
    }
    AttributeType(s);
    p.attributes.push_back(std::move(s));
  }
  return p;
}

}  // namespace

void WriteXdmf(const std::string& xdmf_path, const H5File& h5, const XdmfParticles& spec) {
  WriteXdmf(xdmf_path, h5, std::span<const XdmfParticles>(&spec, 1));
}

void WriteXdmf(const std::string& xdmf_path, const H5File& h5,
               std::span<const XdmfParticles> segments) {
  if (segments.empty()) Fail(xdmf_path, ": no particle segments to describe");
  std::vector<Prepared> parts;
  for (const auto& spec : segments) {
    Prepared p = Prepare(h5, spec);  // checked even when it has no frames
    if (p.frames == 0) continue;
    if (!parts.empty() && !(p.times.front() > parts.back().times.back())) {
      Fail(h5.FileName(), ": ", spec.position, ": its first frame (t = ", p.times.front(),
           " s) does not follow the previous segment's last (t = ", parts.back().times.back(),
           " s)");
    }
    parts.push_back(std::move(p));
  }

  const fs::path xdmf_dir = fs::absolute(xdmf_path).parent_path();
  const std::string h5_ref =
      fs::absolute(h5.FileName()).lexically_relative(xdmf_dir).generic_string();

  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
      << "  <Domain>\n"
      << "    <Grid Name=\"" << Escape(segments.front().grid_name)
      << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Prepared& p : parts) {
    for (std::size_t f = 0; f < p.frames; ++f) {
      const std::string in = "          ";
      xml << "      <Grid Name=\"" << Escape(p.grid_name) << "_" << p.steps[f]
          << "\" GridType=\"Uniform\">\n"
          << "        <Time Value=\"" << FormatTime(p.times[f]) << "\"/>\n"
          << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << p.n
          << "\" NodesPerElement=\"1\"/>\n"
          << "        <Geometry GeometryType=\"XYZ\">\n"
          << DataItem(p.geometry, f, h5_ref, in) << "        </Geometry>\n";
      for (const auto& a : p.attributes) {
        xml << "        <Attribute Name=\"" << Escape(a.name) << "\" AttributeType=\""
            << AttributeType(a) << "\" Center=\"Node\">\n"
            << DataItem(a, f, h5_ref, in) << "        </Attribute>\n";
      }
      xml << "      </Grid>\n";
    }
  }
  xml << "    </Grid>\n  </Domain>\n</Xdmf>\n";

  WriteFileAtomically(xdmf_path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << xml.str();
    out.close();
    if (!out) Fail(xdmf_path, ": cannot write '", temp, "'");
  });
}

}  // namespace seedbed::io
