#include "standee/runtime/views.h"

namespace standee {
namespace {
constexpr std::array<std::string_view, kViewCount> kNames = {"front", "front_right", "right", "rear_right",
                                                             "rear",  "rear_left",   "left",  "front_left"};
}  // namespace

std::string_view viewName(View view) { return kNames[static_cast<std::size_t>(viewIndex(view))]; }

std::optional<View> viewFromName(std::string_view name) {
  for (View view : kAllViews) {
    if (viewName(view) == name) return view;
  }
  return std::nullopt;
}

}  // namespace standee
