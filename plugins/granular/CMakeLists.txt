# The slot framework shared by the built-in models (granular_kernel.h, granular_model.cc). It is
# not a model itself, so it registers nothing.
target_sources(seedbed PRIVATE granular_model.cc)
