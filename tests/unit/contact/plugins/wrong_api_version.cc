// A plugin that reports an API version other than the host's, to test that the loader refuses it
// (it must never call the register function).
#include <cstdlib>

#include "seedbed/contact/model.h"

extern "C" __attribute__((visibility("default"))) int seedbed_contact_plugin_api_version() {
  return seedbed::contact::kPluginApiVersion + 41;
}

extern "C" __attribute__((visibility("default"))) void seedbed_contact_plugin_register(
    seedbed::contact::ModelRegistrar*) {
  std::abort();
}
