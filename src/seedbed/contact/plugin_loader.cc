#include "seedbed/contact/plugin_loader.h"

#include <dlfcn.h>

#include <filesystem>
#include <system_error>

namespace seedbed::contact {

namespace {

// Reads a symbol without the object-to-function pointer cast that -Wpedantic rejects.
template <class Function>
Function Symbol(void* handle, const char* name) {
  void* address = dlsym(handle, name);
  Function f = nullptr;
  static_assert(sizeof(f) == sizeof(address));
  __builtin_memcpy(&f, &address, sizeof(f));
  return f;
}

}  // namespace

LoadedPlugin LoadPlugin(const std::string& path, ModelRegistry& registry) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    Fail("contact plugin '", path, "': no such file");
  }
  LoadedPlugin result;
  result.path = fs::canonical(path, ec).string();
  if (ec) result.path = path;
  if (registry.HasPlugin(result.path)) return result;

  void* handle = dlopen(result.path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    Fail("contact plugin '", path, "' cannot be loaded: ", why ? why : "unknown reason");
  }
  auto version = Symbol<PluginVersionFunction>(handle, kPluginVersionSymbol);
  auto register_models = Symbol<PluginRegisterFunction>(handle, kPluginRegisterSymbol);
  if (version == nullptr || register_models == nullptr) {
    dlclose(handle);
    Fail("contact plugin '", path, "' is not a seedbed contact plugin: it does not export ",
         version == nullptr ? kPluginVersionSymbol : kPluginRegisterSymbol,
         " (define the entry points with SEEDBED_CONTACT_PLUGIN)");
  }
  const int plugin_version = version();
  if (plugin_version != kPluginApiVersion) {
    dlclose(handle);
    Fail("contact plugin '", path, "' was built for contact-model API version ", plugin_version,
         ", but this seedbed provides API version ", kPluginApiVersion,
         ": rebuild the plugin against this seedbed");
  }

  const std::size_t before = registry.Names().size();
  registry.SetOrigin("plugin " + result.path);
  try {
    register_models(&registry);
  } catch (...) {
    registry.SetOrigin("built-in");
    throw;
  }
  registry.SetOrigin("built-in");
  registry.AddPlugin(result.path);
  std::vector<std::string> names = registry.Names();
  result.models.assign(names.begin() + static_cast<std::ptrdiff_t>(before), names.end());
  return result;
}

}  // namespace seedbed::contact
