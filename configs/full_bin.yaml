# The paper's full soil bin: 3000 mm of travel, 1700 mm wide (walls on both sides, the 1100 mm
# roller in the middle), 400 mm of soil: about two million spheres. Same soil as configs/slice.yaml.
include: [slice.yaml]
bed:
  length_m: 3.0
  width_m: 1.7
  depth_m: 0.4
  periodic: false
# The paper's 19 probes: over the full track they stand far apart (configs/slice.yaml has 4).
probes: {count: 19}
