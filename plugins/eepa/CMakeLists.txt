# EEPA contact model (SPEC section 3). Kernel: eepa_kernel.h; parameters: eepa_model.cc.
seedbed_builtin_model(NAME eepa REGISTER RegisterEepaModels SOURCES eepa_model.cc)
