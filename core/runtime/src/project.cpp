#include "standee/runtime/project.h"

namespace standee {

const Part* Project::findPart(std::string_view partName) const {
  for (const Part& part : parts) {
    if (part.name == partName) return &part;
  }
  return nullptr;
}

CharacterSettings effectiveSettings(const Project& project, const Part& part) {
  CharacterSettings settings = project.settings;
  if (part.overrides.zeta) settings.zeta = *part.overrides.zeta;
  if (part.overrides.xi) settings.xi = *part.overrides.xi;
  if (part.overrides.thresholdHalfWidthDeg) settings.thresholdHalfWidthDeg = *part.overrides.thresholdHalfWidthDeg;
  return settings;
}

}  // namespace standee
