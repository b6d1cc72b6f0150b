// Number formatting shared by messages, CSV files and `describe`: the shortest text that reads
// back to the same value, independent of the locale.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

namespace spotter {

/// Shortest round-trip text of a double ("0.1", "1e-05", "inf").
inline std::string FormatDouble(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

/// Shortest round-trip text of a float (for float32 observations).
inline std::string FormatFloat(float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

/// Appends the shortest round-trip text of `value` to `out` without a temporary string.
inline void AppendDouble(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}
inline void AppendFloat(std::string& out, float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

/// "[1, 0.5, -2]": the shortest round-trip text of each entry of a vector (Eigen or std).
template <class Vector>
std::string FormatVector(const Vector& v) {
  std::string text = "[";
  for (decltype(v.size()) i = 0; i < v.size(); ++i) {
    if (i > 0) text += ", ";
    AppendDouble(text, static_cast<double>(v[i]));
  }
  return text + "]";
}

/// A duration for progress lines: "m:ss", or "h:mm:ss" from an hour on; "--:--" when unknown.
inline std::string ClockText(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  auto two = [](long v) { return std::string(v < 10 ? "0" : "") + std::to_string(v); };
  if (s >= 3600) return std::to_string(s / 3600) + ":" + two((s / 60) % 60) + ":" + two(s % 60);
  return std::to_string(s / 60) + ":" + two(s % 60);
}

}  // namespace spotter
