// The host's ParamReader over a seedbed::Config node (a material pair's `params:` mapping). Reads
// go through Config, so they are recorded (Config::CheckAllUsed rejects unknown keys with their
// full path), defaults are written into the resolved config and non-finite numbers are refused.
#pragma once

#include "seedbed/contact/model.h"
#include "seedbed/core/config.h"

namespace seedbed::contact {

class ConfigParamReader final : public ParamReader {
 public:
  explicit ConfigParamReader(Config node) : node_(std::move(node)) {}

  bool Has(std::string_view name) const override { return node_.Has(name); }
  double Number(std::string_view name, double default_value) const override;
  double RequireNumber(std::string_view name) const override;
  bool Flag(std::string_view name, bool default_value) const override;
  std::string Text(std::string_view name, std::string_view default_value) const override;
  [[noreturn]] void Reject(std::string_view name, std::string_view why) const override;

 private:
  Config node_;
};

}  // namespace seedbed::contact
