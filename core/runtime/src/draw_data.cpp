#include "standee/runtime/draw_data.h"

#include "standee/runtime/views.h"

namespace standee {

static_assert(sizeof(StandeeVertex) == sizeof(TransitionVertex), "vertex layouts must match");

StandeeLayer cLayer(const TransitionLayer& layer) {
  return {static_cast<int32_t>(layer.kind),
          layer.firstIndex,
          layer.indexCount,
          layer.blend,
          layer.opacity,
          layer.cutThreshold};
}

StandeePart cPart(const PartState& part, const StandeeLayer* layers) {
  StandeePart out{};
  out.part = part.part;
  out.source_view = viewIndex(part.from);
  out.target_view = viewIndex(part.to);
  out.t = static_cast<float>(part.t);
  out.parallax_px = static_cast<float>(part.parallaxPx);
  out.draw_order = part.drawOrder;
  if (part.frame) {
    out.vertices = reinterpret_cast<const StandeeVertex*>(part.frame->vertices.data());
    out.vertex_count = static_cast<int32_t>(part.frame->vertices.size());
    out.indices = part.frame->indices.data();
    out.index_count = static_cast<int32_t>(part.frame->indices.size());
    out.layers = layers;
    out.layer_count = static_cast<int32_t>(part.frame->layers.size());
  }
  return out;
}

}  // namespace standee
