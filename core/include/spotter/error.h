// The SDK's exception types. Anything a user can cause (a bad parameter, a missing plugin, an
// incompatible pairing) is reported by throwing one of these, with a one-line message of the
// shape "who: what is wrong; what is allowed".
#pragma once

#include <stdexcept>
#include <string>

#include "spotter/export.h"

namespace spotter {

/// Base of every error Spotter reports.
class SPOTTER_API Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
  ~Error() override;
};

/// A parameter value or key that the schema rejects, or a bad configuration value.
class SPOTTER_API ParamError : public Error {
 public:
  using Error::Error;
  ~ParamError() override;
};

/// A plugin file that cannot be loaded, or a plugin that cannot be found or created.
class SPOTTER_API PluginError : public Error {
 public:
  using Error::Error;
  ~PluginError() override;
};

/// Two plugins that cannot work together (a missing signal, a missing capability).
class SPOTTER_API CompatibilityError : public Error {
 public:
  using Error::Error;
  ~CompatibilityError() override;
};

/// A broken contract between components (for example Step() after the episode ended).
class SPOTTER_API ContractError : public Error {
 public:
  using Error::Error;
  ~ContractError() override;
};

}  // namespace spotter

/// Throws spotter::Error-derived `Type` with `message` unless `condition` holds. For conditions
/// that a user can cause; the message must say who, what is wrong and what is allowed.
#define SPOTTER_THROW_UNLESS(condition, Type, message) \
  do {                                                 \
    if (!(condition)) throw Type(message);             \
  } while (false)
