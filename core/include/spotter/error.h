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

/// A plugin's call that threw: who (kind and name), which call, and what it said. The host
/// adds where (the step) when it reports it.
class SPOTTER_API PluginCallError : public Error {
 public:
  PluginCallError(const std::string& who, const std::string& call, const std::string& what);
  ~PluginCallError() override;
  /// "boundary 'x' threw in Check at step 1234: what it said".
  std::string AtStep(long long step) const;

 private:
  std::string who_, call_, what_;
};

/// The plugin call under way, for a crash report (a signal handler reads it).
struct PluginCallSite {
  const char* who = nullptr;
  const char* call = nullptr;
};
SPOTTER_API PluginCallSite& CurrentPluginCall();

/// Marks `who`'s `call` as the one under way while it lives.
class PluginCallScope {
 public:
  PluginCallScope(const std::string& who, const char* call)
      : site_(CurrentPluginCall()), saved_(site_) {
    site_ = {who.c_str(), call};
  }
  ~PluginCallScope() { site_ = saved_; }
  PluginCallScope(const PluginCallScope&) = delete;
  PluginCallScope& operator=(const PluginCallScope&) = delete;

 private:
  PluginCallSite& site_;
  PluginCallSite saved_;
};

/// Calls `f`, turning anything it throws into a PluginCallError naming `who` and `call`.
template <class F>
decltype(auto) CallPlugin(const std::string& who, const char* call, F&& f) {
  const PluginCallScope scope(who, call);
  try {
    return f();
  } catch (const PluginCallError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginCallError(who, call, e.what());
  } catch (...) {
    throw PluginCallError(who, call, "an exception that is not a std::exception");
  }
}

}  // namespace spotter

/// Throws spotter::Error-derived `Type` with `message` unless `condition` holds. For conditions
/// that a user can cause; the message must say who, what is wrong and what is allowed.
#define SPOTTER_THROW_UNLESS(condition, Type, message) \
  do {                                                 \
    if (!(condition)) throw Type(message);             \
  } while (false)
