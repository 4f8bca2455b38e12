# Linear spring-dashpot contact model. Kernel: linear_kernel.h; parameters: linear_model.cc.
seedbed_builtin_model(NAME linear REGISTER RegisterLinearModels SOURCES linear_model.cc)
