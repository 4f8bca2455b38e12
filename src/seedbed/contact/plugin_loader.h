// Loading contact-model plugins: shared libraries built against the installed seedbed package
// (plugins/README.md) that export the two entry points of model.h (SEEDBED_CONTACT_PLUGIN).
#pragma once

#include <string>
#include <vector>

#include "seedbed/contact/registry.h"

namespace seedbed::contact {

struct LoadedPlugin {
  std::string path;                 // canonical path of the library
  std::vector<std::string> models;  // names it registered (empty if it was already loaded)
};

// dlopens the library at `path`, checks its API version against kPluginApiVersion and lets it
// register its models into `registry` (their origin is the path). Loading the same file twice into
// one registry is a no-op. Throws Error naming the path when the file does not exist, cannot be
// loaded (with dlerror's reason), lacks an entry point, was built for another API version (naming
// both versions), or registers a name that is already taken.
//
// A loaded library is never unloaded: the models it creates run its code for as long as the
// process lives.
LoadedPlugin LoadPlugin(const std::string& path, ModelRegistry& registry);

}  // namespace seedbed::contact
