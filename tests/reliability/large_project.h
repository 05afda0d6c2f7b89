// A large project for the save torture tests: the mannequin with its parts repeated and extra pins,
// a few MB of canonical JSON. Two variants differ in the name and in the last part's pins, so a
// torn or mixed file matches neither.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "standee/runtime/limits.h"
#include "standee/runtime/project_json.h"

namespace standee::test {

inline Project largeProject(const Project& sample, int variant, int copies = 8, int pinsPerPart = 40) {
  Project project = sample;
  project.name = sample.name + (variant == 0 ? " (version A)" : " (version B)");
  project.parts.clear();
  for (int copy = 0; copy < copies; ++copy) {
    for (const Part& source : sample.parts) {
      if (static_cast<int>(project.parts.size()) >= limits::kMaxParts) break;
      Part part = source;
      if (copy > 0) part.name = source.name + "_c" + std::to_string(copy);
      for (int i = 0; i < pinsPerPart; ++i) {
        Pin pin = source.pins.empty() ? Pin{} : source.pins[static_cast<std::size_t>(i) % source.pins.size()];
        pin.points[0].x += 0.25 * i;
        pin.points[1].y += 0.25 * i;
        part.pins.push_back(pin);
      }
      project.parts.push_back(std::move(part));
    }
  }
  if (!project.parts.empty() && variant != 0) {
    Part& last = project.parts.back();
    last.pins.push_back(Pin{});
  }
  return project;
}

/// The whole file (empty if missing), read in one go: test::readText is too slow for MBs x 300.
inline std::string readWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return {};
  std::string bytes(static_cast<std::size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

}  // namespace standee::test
