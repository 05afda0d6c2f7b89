// A frame's draw data in the C ABI's shapes (standee.h): what standee_instance_part returns, and
// what the reference renderer (ui/render/reference) draws for C++ callers too.
#pragma once

#include "standee/runtime/character.h"
#include "standee/standee.h"

namespace standee {

StandeeLayer cLayer(const TransitionLayer& layer);

/// The part as the C ABI describes it. `layers` holds cLayer of each of its frame's layers and
/// must outlive the result; the vertices and indices are the frame's own.
StandeePart cPart(const PartState& part, const StandeeLayer* layers);

}  // namespace standee
