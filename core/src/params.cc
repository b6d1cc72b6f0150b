#include "spotter/params.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "spotter/error.h"
#include "spotter/format.h"

namespace spotter {
namespace {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string Join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += separator;
    out += items[i];
  }
  return out;
}

const char* TypeOfValue(const ParamValue& v) {
  switch (v.index()) {
    case 0:
      return "bool";
    case 1:
      return "int";
    case 2:
      return "double";
    default:
      return "string";
  }
}

std::string Quoted(const std::string& text) { return "'" + text + "'"; }

}  // namespace

const char* ParamTypeName(ParamType type) {
  switch (type) {
    case ParamType::kBool:
      return "bool";
    case ParamType::kInt:
      return "int";
    case ParamType::kDouble:
      return "double";
    case ParamType::kString:
      return "string";
    case ParamType::kChoice:
      return "choice";
  }
  return "unknown";
}

std::string FormatParamValue(const ParamValue& value) {
  switch (value.index()) {
    case 0:
      return std::get<bool>(value) ? "true" : "false";
    case 1:
      return std::to_string(std::get<std::int64_t>(value));
    case 2:
      return FormatDouble(std::get<double>(value));
    default:
      return std::get<std::string>(value);
  }
}

std::string ParamSpec::AllowedText() const {
  switch (type) {
    case ParamType::kBool:
      return "true|false";
    case ParamType::kString:
      return "any";
    case ParamType::kChoice:
      return Join(choices, "|");
    case ParamType::kInt:
    case ParamType::kDouble:
      break;
  }
  auto num = [&](double v) {
    return type == ParamType::kInt ? std::to_string(static_cast<std::int64_t>(v)) : FormatDouble(v);
  };
  if (min && max) return "[" + num(*min) + ", " + num(*max) + "]";
  if (min) return ">= " + num(*min);
  if (max) return "<= " + num(*max);
  return "any";
}

// ---- ParamValues -------------------------------------------------------------------------------

const ParamValue* ParamValues::Find(const std::string& key) const {
  for (const auto& [k, v] : items_) {
    if (k == key) return &v;
  }
  return nullptr;
}

void ParamValues::Set(const std::string& key, ParamValue value) {
  for (auto& [k, v] : items_) {
    if (k == key) {
      v = std::move(value);
      return;
    }
  }
  items_.emplace_back(key, std::move(value));
}

const ParamValue& ParamValues::Get(const std::string& key) const {
  const ParamValue* v = Find(key);
  if (v == nullptr) throw ContractError("parameter '" + key + "' is not declared in the schema");
  return *v;
}

namespace {
template <class T>
const T& As(const ParamValue& v, const std::string& key, const char* wanted) {
  const T* p = std::get_if<T>(&v);
  if (p == nullptr) {
    throw ContractError("parameter '" + key + "' is a " + TypeOfValue(v) + ", read as " + wanted);
  }
  return *p;
}
}  // namespace

bool ParamValues::GetBool(const std::string& key) const { return As<bool>(Get(key), key, "bool"); }
std::int64_t ParamValues::GetInt(const std::string& key) const {
  return As<std::int64_t>(Get(key), key, "int");
}
double ParamValues::GetDouble(const std::string& key) const {
  return As<double>(Get(key), key, "double");
}
const std::string& ParamValues::GetString(const std::string& key) const {
  return As<std::string>(Get(key), key, "string");
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  for (char c : text + ",") {
    if (c == ',') {
      if (!item.empty()) out.push_back(item);
      item.clear();
    } else if (c != ' ' && c != '\t') {
      item += c;
    }
  }
  return out;
}

std::pair<std::string, std::string> SplitSetting(const std::string& who, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ParamError(who + ": setting " + Quoted(text) + " is not KEY=VALUE");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

// ---- ParamSchema -------------------------------------------------------------------------------

ParamSchema& ParamSchema::Add(ParamSpec spec) {
  if (Find(spec.key) != nullptr) throw ContractError("parameter '" + spec.key + "' declared twice");
  specs_.push_back(std::move(spec));
  return *this;
}

ParamSchema& ParamSchema::Bool(std::string key, bool default_value, std::string doc) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = ParamType::kBool;
  s.default_value = default_value;
  s.doc = std::move(doc);
  return Add(std::move(s));
}

ParamSchema& ParamSchema::Int(std::string key, std::int64_t default_value, std::string unit,
                              std::string doc) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = ParamType::kInt;
  s.default_value = default_value;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return Add(std::move(s));
}

ParamSchema& ParamSchema::Double(std::string key, double default_value, std::string unit,
                                 std::string doc) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = ParamType::kDouble;
  s.default_value = default_value;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return Add(std::move(s));
}

ParamSchema& ParamSchema::String(std::string key, std::string default_value, std::string doc) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = ParamType::kString;
  s.default_value = std::move(default_value);
  s.doc = std::move(doc);
  return Add(std::move(s));
}

ParamSchema& ParamSchema::Choice(std::string key, std::string default_value,
                                 std::vector<std::string> choices, std::string doc) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = ParamType::kChoice;
  s.default_value = std::move(default_value);
  s.choices = std::move(choices);
  s.doc = std::move(doc);
  return Add(std::move(s));
}

ParamSchema& ParamSchema::Range(double min, double max) { return Min(min).Max(max); }

ParamSchema& ParamSchema::Min(double min) {
  if (specs_.empty()) throw ContractError("ParamSchema::Min before any parameter");
  specs_.back().min = min;
  return *this;
}

ParamSchema& ParamSchema::Max(double max) {
  if (specs_.empty()) throw ContractError("ParamSchema::Max before any parameter");
  specs_.back().max = max;
  return *this;
}

const ParamSpec* ParamSchema::Find(const std::string& key) const {
  for (const auto& s : specs_) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

ParamValues ParamSchema::Defaults() const {
  ParamValues values;
  for (const auto& s : specs_) {
    try {
      Check("schema", s, s.default_value);
    } catch (const ParamError& e) {
      throw ContractError(std::string("default breaks its own schema: ") + e.what());
    }
    values.Set(s.key, s.default_value);
  }
  return values;
}

ParamValue ParamSchema::Parse(const std::string& who, const ParamSpec& spec,
                              const std::string& text) {
  const std::string head = who + ": parameter " + Quoted(spec.key) + " = " + Quoted(text);
  switch (spec.type) {
    case ParamType::kBool: {
      if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
      if (text == "false" || text == "0" || text == "no" || text == "off") return false;
      throw ParamError(head + " is not a bool; allowed: true, false");
    }
    case ParamType::kInt: {
      std::int64_t v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
        throw ParamError(head + " is not an integer");
      }
      return v;
    }
    case ParamType::kDouble: {
      double v = 0;
      const char* begin = text.data();
      if (!text.empty() && text[0] == '+') ++begin;
      const auto r = std::from_chars(begin, text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() ||
          std::isnan(v)) {
        throw ParamError(head + " is not a number");
      }
      return v;
    }
    case ParamType::kString:
    case ParamType::kChoice:
      return text;
  }
  throw ContractError("unknown parameter type");
}

void ParamSchema::Check(const std::string& who, const ParamSpec& spec, const ParamValue& value) {
  const std::string head =
      who + ": parameter " + Quoted(spec.key) + " = " + Quoted(FormatParamValue(value));
  const bool type_ok = [&] {
    switch (spec.type) {
      case ParamType::kBool:
        return std::holds_alternative<bool>(value);
      case ParamType::kInt:
        return std::holds_alternative<std::int64_t>(value);
      case ParamType::kDouble:
        return std::holds_alternative<double>(value);
      case ParamType::kString:
      case ParamType::kChoice:
        return std::holds_alternative<std::string>(value);
    }
    return false;
  }();
  if (!type_ok) {
    throw ParamError(head + " is a " + TypeOfValue(value) + "; expected " +
                     ParamTypeName(spec.type));
  }
  if (spec.type == ParamType::kChoice) {
    const auto& s = std::get<std::string>(value);
    if (std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end()) {
      throw ParamError(head + " is not allowed; choices: " + Join(spec.choices, ", "));
    }
  }
  if (spec.type == ParamType::kInt || spec.type == ParamType::kDouble) {
    const double v = spec.type == ParamType::kInt
                         ? static_cast<double>(std::get<std::int64_t>(value))
                         : std::get<double>(value);
    if ((spec.min && v < *spec.min) || (spec.max && v > *spec.max)) {
      std::string msg = head + " is out of range " + spec.AllowedText();
      if (!spec.unit.empty()) msg += " " + spec.unit;
      throw ParamError(msg);
    }
  }
}

ParamValues ParamSchema::Resolve(const std::string& who, const Settings& settings) const {
  ParamValues values = Defaults();
  for (const auto& [key, text] : settings) {
    const ParamSpec* spec = Find(key);
    if (spec == nullptr) {
      std::vector<std::string> known;
      std::string best;
      std::size_t best_distance = 3;
      for (const auto& s : specs_) {
        known.push_back(s.key);
        const std::size_t d = EditDistance(key, s.key);
        if (d < best_distance) {
          best_distance = d;
          best = s.key;
        }
      }
      std::string msg = who + ": unknown parameter " + Quoted(key) +
                        "; known: " + (known.empty() ? std::string("(none)") : Join(known, ", "));
      if (!best.empty()) msg += " (did you mean " + Quoted(best) + "?)";
      throw ParamError(msg);
    }
    ParamValue value = Parse(who, *spec, text);
    Check(who, *spec, value);
    values.Set(key, std::move(value));
  }
  return values;
}

}  // namespace spotter
