// Small JSON helpers shared by the viewer's file readers (scene, camera path): bounded parsing
// and typed field reads that report "FILE: /json/pointer: what".
#pragma once

#include <cmath>
#include <cstdio>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "standee/runtime/expected.h"
#include "standee/runtime/limits.h"

namespace standee::render::json_reading {

using Json = nlohmann::json;

/// Parses `text` (bounded size and nesting). Errors name the file and, for syntax, the line.
inline Expected<Json> parse(const std::string& text, const std::string& file) {
  if (text.size() > limits::kMaxJsonFileBytes) {
    return Error{file, "", "JSON text is over the limit of " + std::to_string(limits::kMaxJsonFileBytes) + " bytes"};
  }
  bool tooDeep = false;
  Json root;
  try {
    root = Json::parse(text, [&](int depth, Json::parse_event_t, Json&) {
      if (depth > limits::kMaxJsonDepth) tooDeep = true;
      return !tooDeep;
    });
  } catch (const Json::parse_error& e) {
    std::size_t line = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) line += text[i] == '\n';
    std::string what = e.what();
    const auto at = what.find("syntax error");
    return Error{file, "line " + std::to_string(line),
                 "malformed JSON: " + (at == std::string::npos ? what : what.substr(at))};
  }
  if (tooDeep) {
    return Error{file, "", "JSON nesting is deeper than " + std::to_string(limits::kMaxJsonDepth) + " levels"};
  }
  return root;
}

/// Reads fields of one JSON object; the first problem is kept (later reads are skipped).
struct FieldReader {
  std::string file;
  std::string pointer;  ///< JSON pointer of the object, e.g. "/characters/2".
  const Json& object;
  std::optional<Error> problem;

  void fail(const std::string& key, const std::string& what) {
    if (!problem) problem = Error{file, pointer + (key.empty() ? "" : "/" + key), what};
  }
  const Json* find(const std::string& key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }
  std::optional<double> number(const std::string& key, double lowest, double highest) {
    const Json* value = find(key);
    if (!value) return std::nullopt;
    if (!value->is_number() || !std::isfinite(value->get<double>())) {
      fail(key, "expected a number");
      return std::nullopt;
    }
    const double v = value->get<double>();
    if (v < lowest || v > highest) {
      fail(key, "expected a number from " + trim(lowest) + " to " + trim(highest) + ", found " + trim(v));
      return std::nullopt;
    }
    return v;
  }
  /// An array of `minCount`..3 numbers (missing trailing ones stay as in `fallback`).
  std::optional<glm::vec3> vector(const std::string& key, std::size_t minCount, double limit, glm::vec3 fallback) {
    const Json* value = find(key);
    if (!value) return std::nullopt;
    if (!value->is_array() || value->size() < minCount || value->size() > 3) {
      fail(key, "expected an array of " + std::to_string(minCount) + (minCount == 3 ? "" : " or 3") + " numbers");
      return std::nullopt;
    }
    glm::vec3 v = fallback;
    for (std::size_t i = 0; i < value->size(); ++i) {
      const Json& n = (*value)[i];
      if (!n.is_number() || !std::isfinite(n.get<double>()) || std::abs(n.get<double>()) > limit) {
        fail(key, "element " + std::to_string(i) + " is not a number within ±" + trim(limit));
        return std::nullopt;
      }
      v[static_cast<int>(i)] = static_cast<float>(n.get<double>());
    }
    return v;
  }
  std::optional<glm::vec3> colour(const std::string& key) {
    auto c = vector(key, 3, 1.0e9, glm::vec3(0.0f));
    if (c && (glm::any(glm::lessThan(*c, glm::vec3(0.0f))) || glm::any(glm::greaterThan(*c, glm::vec3(1.0f))))) {
      fail(key, "colour components must be from 0 to 1");
      return std::nullopt;
    }
    return c;
  }
  std::optional<std::string> string(const std::string& key) {
    const Json* value = find(key);
    if (!value) return std::nullopt;
    if (!value->is_string()) {
      fail(key, "expected a string");
      return std::nullopt;
    }
    std::string s = value->get<std::string>();
    if (s.size() > limits::kMaxStringBytes) {
      fail(key, "string is longer than " + std::to_string(limits::kMaxStringBytes) + " bytes");
      return std::nullopt;
    }
    return s;
  }
  /// Problems for keys not in `known` (typos should not pass silently).
  void rejectUnknown(const std::vector<std::string>& known) {
    for (auto it = object.begin(); it != object.end(); ++it) {
      bool found = false;
      for (const std::string& k : known) found = found || k == it.key();
      if (!found) fail(it.key(), "unknown field");
    }
  }

  static std::string trim(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
  }
};

/// Checks {"format": {"name": NAME, "version": <= VERSION}}.
inline Status checkFormat(const Json& root, const std::string& file, const std::string& name, int version) {
  if (!root.is_object()) return Error{file, "", "expected a JSON object at the top"};
  const auto format = root.find("format");
  if (format == root.end() || !format->is_object()) {
    return Error{file, "/format", "missing: expected {\"name\": \"" + name + "\", \"version\": N}"};
  }
  const auto n = format->find("name");
  if (n == format->end() || !n->is_string() || n->get<std::string>() != name) {
    return Error{file, "/format/name", "expected \"" + name + "\""};
  }
  const auto v = format->find("version");
  if (v == format->end() || !v->is_number_integer() || v->get<long long>() < 1) {
    return Error{file, "/format/version", "expected a positive integer"};
  }
  if (v->get<long long>() > version) {
    return Error{file, "/format/version",
                 "version " + std::to_string(v->get<long long>()) + " is newer than this program reads (" +
                     std::to_string(version) + ")"};
  }
  return Done{};
}

}  // namespace standee::render::json_reading
