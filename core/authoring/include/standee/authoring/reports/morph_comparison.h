// The ways a joint part's transition can be shown, for side-by-side comparisons (the quality
// report, the real-art page, the editor's preview): what is built (BDH or ARAP per piece), the
// ARAP (Alexa et al. 2000) and linear baselines between the same two keyframe meshes, a
// cross-fade, and the nearest view alone. One enumeration for all of them.
#pragma once

#include <string_view>

#include "standee/runtime/character.h"

namespace standee::authoring {

/// Bdh, Arap and Linear come first: the editor's preview offers those three (by index).
enum class MorphMethod { Bdh, Arap, Linear, CrossFade, Snap };

/// "bdh", "arap", "linear", "cross-fade", "snap".
std::string_view morphMethodName(MorphMethod method);

/// The morph factory of `method` for CharacterInstance: null for Bdh (each transition's own data)
/// and for CrossFade and Snap (a cross-fade build and RigOptions::snap show those); ARAP or
/// linear vertex interpolation between the transition's two keyframe meshes otherwise. A
/// transition ARAP cannot factorize keeps its own data and counts in `fallbacks` (if given; the
/// factory must not outlive it).
CharacterInstance::MorphFactory morphFactoryFor(MorphMethod method, int* fallbacks = nullptr);

}  // namespace standee::authoring
