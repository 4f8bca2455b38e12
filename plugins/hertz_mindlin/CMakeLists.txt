# Hertz-Mindlin (no slip) contact model. Kernel: hertz_mindlin_kernel.h.
seedbed_builtin_model(NAME hertz_mindlin REGISTER RegisterHertzMindlinModels
                      SOURCES hertz_mindlin_model.cc)
