#include "standee/runtime/expected.h"

namespace standee {

std::string Error::message() const {
  std::string text;
  if (!file.empty()) text += file + ": ";
  if (!where.empty()) text += where + ": ";
  text += what;
  return text;
}

}  // namespace standee
