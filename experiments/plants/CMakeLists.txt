# Plants of the closed-loop experiments (see experiments/control/plant.h). A new plant adds its
# sources here and one line to builtin_plants.cc.
target_sources(seedbed_experiments PRIVATE
  builtin_plants.cc
  dem_plant.cc
  random_fields.cc
  surrogate_plant.cc)
