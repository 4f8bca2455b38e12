target_sources(seedbed_calibration PRIVATE response_surface.cc curve_fit.cc)
