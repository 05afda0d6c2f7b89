// Reading fields of parsed JSON that may be hostile. nlohmann's value(key, default) throws when
// the field has another type and converts an out-of-range number to int with undefined
// behaviour (both found by fuzzing the recovery loader); these return the fallback instead.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace standee::json_fields {

/// The string at `key` of `object`, or `fallback` when `object` is not an object or the field is
/// missing or not a string.
template <class Json>
std::string string(const Json& object, const char* key, const std::string& fallback = {}) {
  if (!object.is_object()) return fallback;
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->template get<std::string>() : fallback;
}

/// The integer at `key` of `object`, when it is an integer within [lo, hi]; nullopt otherwise
/// (missing, another type, a fraction, out of range).
template <class Json>
std::optional<std::int64_t> integer(const Json& object, const char* key, std::int64_t lo = INT32_MIN,
                                    std::int64_t hi = INT32_MAX) {
  if (!object.is_object()) return std::nullopt;
  const auto it = object.find(key);
  if (it == object.end()) return std::nullopt;
  std::int64_t value = 0;
  if (it->is_number_unsigned()) {
    const auto u = it->template get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(INT64_MAX)) return std::nullopt;
    value = static_cast<std::int64_t>(u);
  } else if (it->is_number_integer()) {
    value = it->template get<std::int64_t>();
  } else {
    return std::nullopt;
  }
  if (value < lo || value > hi) return std::nullopt;
  return value;
}

}  // namespace standee::json_fields
