#include "seedbed/contact/config_params.h"

namespace seedbed::contact {

double ConfigParamReader::Number(std::string_view name, double default_value) const {
  return node_.Get<double>(name, default_value);
}

double ConfigParamReader::RequireNumber(std::string_view name) const {
  return node_.Require<double>(name);
}

bool ConfigParamReader::Flag(std::string_view name, bool default_value) const {
  return node_.Get<bool>(name, default_value);
}

std::string ConfigParamReader::Text(std::string_view name, std::string_view default_value) const {
  return node_.Get<std::string>(name, std::string(default_value));
}

void ConfigParamReader::Reject(std::string_view name, std::string_view why) const {
  const std::string path = node_.KeyPath(name);
  if (node_.Has(name) && node_.Node()[std::string(name)].IsScalar()) {
    Fail(node_.Origin(), ": ", path, " = ", node_.Node()[std::string(name)].Scalar(), ": ", why);
  }
  Fail(node_.Origin(), ": ", path, ": ", why);
}

}  // namespace seedbed::contact
