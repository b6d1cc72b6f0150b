// Typed parameter schemas.
//
// Every plugin declares its parameters once, in a ParamSchema: key, type, default, allowed range
// or choices, unit and one doc line. The host validates `KEY=VALUE` settings against it before
// the plugin's constructor runs, so every plugin's messages have the same shape; it also prints
// `spotter describe` and records the resolved values in run folders from it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "spotter/export.h"

namespace spotter {

enum class ParamType { kBool, kInt, kDouble, kString, kChoice };

/// "bool", "int", "double", "string", "choice".
SPOTTER_API const char* ParamTypeName(ParamType type);

/// A parameter value. kChoice values are strings.
using ParamValue = std::variant<bool, std::int64_t, double, std::string>;

/// The text form of a value as `--set` takes it and `describe` prints it (doubles in their
/// shortest round-trip form).
SPOTTER_API std::string FormatParamValue(const ParamValue& value);

/// One declared parameter.
struct SPOTTER_API ParamSpec {
  std::string key;
  ParamType type = ParamType::kDouble;
  ParamValue default_value;
  std::optional<double> min;         ///< Inclusive lower bound (kInt, kDouble).
  std::optional<double> max;         ///< Inclusive upper bound (kInt, kDouble).
  std::vector<std::string> choices;  ///< Allowed values (kChoice).
  std::string unit;                  ///< SI unit or "" (for example "deg", "N", "s").
  std::string doc;                   ///< One line.

  /// "[0, 90]", ">= 1", "<= 0", "tanh|relu", "true|false", "any" or "non-empty".
  std::string AllowedText() const;
};

/// A complete set of values for a schema, in declaration order.
class SPOTTER_API ParamValues {
 public:
  /// The value of `key`. @throws ContractError if absent or of another type (a plugin bug).
  bool GetBool(const std::string& key) const;
  std::int64_t GetInt(const std::string& key) const;
  double GetDouble(const std::string& key) const;
  const std::string& GetString(const std::string& key) const;

  /// The value of `key`, or nullptr.
  const ParamValue* Find(const std::string& key) const;
  /// Sets or adds `key`.
  void Set(const std::string& key, ParamValue value);

  const std::vector<std::pair<std::string, ParamValue>>& items() const { return items_; }

  bool operator==(const ParamValues& other) const { return items_ == other.items_; }

 private:
  const ParamValue& Get(const std::string& key) const;
  std::vector<std::pair<std::string, ParamValue>> items_;
};

/// The items of "a, b,c" without blanks and empty items: {"a", "b", "c"}.
SPOTTER_API std::vector<std::string> SplitList(const std::string& text);

/// `KEY=VALUE` settings in the order given; later ones win.
using Settings = std::vector<std::pair<std::string, std::string>>;

/// A plugin by name, with `KEY=VALUE` settings.
struct PluginChoice {
  std::string name;
  Settings settings;
};

/// Splits "KEY=VALUE". @throws ParamError naming `who` if there is no '=' or the key is empty.
SPOTTER_API std::pair<std::string, std::string> SplitSetting(const std::string& who,
                                                             const std::string& text);

/// The declared parameters of one plugin, built fluently:
///
///     ParamSchema()
///         .Double("limit", 10.8, "deg", "half-width of the ring").Range(0, 90)
///         .Double("penalty", -5, "", "reward added at each contact step").Max(0);
class SPOTTER_API ParamSchema {
 public:
  ParamSchema& Bool(std::string key, bool default_value, std::string doc);
  ParamSchema& Int(std::string key, std::int64_t default_value, std::string unit, std::string doc);
  ParamSchema& Double(std::string key, double default_value, std::string unit, std::string doc);
  ParamSchema& String(std::string key, std::string default_value, std::string doc);
  ParamSchema& Choice(std::string key, std::string default_value, std::vector<std::string> choices,
                      std::string doc);
  /// Bounds for the parameter declared last (inclusive).
  ParamSchema& Range(double min, double max);
  ParamSchema& Min(double min);
  ParamSchema& Max(double max);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  /// The spec of `key`, or nullptr.
  const ParamSpec* Find(const std::string& key) const;

  /// Every default. @throws ContractError if a default breaks its own range (a plugin bug).
  ParamValues Defaults() const;

  /// Defaults overridden by `settings`. `who` names the plugin in messages ("env 'cartpole'").
  /// @throws ParamError for an unknown key, an unparsable value or a value out of range.
  ParamValues Resolve(const std::string& who, const Settings& settings) const;

  /// Parses `text` as a value of `spec`. @throws ParamError naming `who`.
  static ParamValue Parse(const std::string& who, const ParamSpec& spec, const std::string& text);
  /// Checks range and choices. @throws ParamError naming `who`.
  static void Check(const std::string& who, const ParamSpec& spec, const ParamValue& value);

 private:
  ParamSchema& Add(ParamSpec spec);
  std::vector<ParamSpec> specs_;
};

}  // namespace spotter
