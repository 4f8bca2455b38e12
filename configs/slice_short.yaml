# The 0.8 m slice: configs/slice.yaml with 0.8 m of travel instead of the paper's 3 m, the
# default until the length result of docs/convergence.md. About a quarter of the spheres and two
# thirds of the steps of the default, so a pass takes minutes instead of half an hour, but Fn
# has not levelled off when its roller stops: its Fn0 is 30 % below the 3 m slice's at
# h = 120 mm (fifteen beds against one) and 8 % below at h = 40 mm (eight against one). For quick
# looks, and for the studies and grids measured on it before the change (docs/scenario.md), which
# moved all of the soil: the active zone of the default slice would cover most of this one.
#   seedbed bed configs/slice_short.yaml --out out/short/bed.h5
include: [slice.yaml]
bed:
  length_m: 0.8
active_zone: {enabled: false}
