// The transition build-data loader (decodeTransition: what `standee-cli build` caches and a
// package carries). Properties: decoded data re-encodes to bytes that decode to the same
// encoding (byte-stable), and evaluating it over t in [0, 1] is safe (validation mirrors the
// interpolator's checks).
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/transition.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace standee;
  auto decoded = decodeTransition(fuzz::text(data, size), "fuzz.sdt");
  if (!decoded) {
    fuzz::require(!decoded.error().message().empty(), "a refused transition says why");
    return 0;
  }
  const std::string encoded = encodeTransition(*decoded);
  auto again = decodeTransition(encoded, "again.sdt");
  fuzz::require(again.ok(), "re-encoded data decodes");
  fuzz::require(encodeTransition(*again) == encoded, "encoding is byte-stable");
  TransitionEvaluator evaluator(*decoded);
  TransitionFrame frame = evaluator.makeFrame();
  for (double t : {0.0, 0.3, 0.5, 1.0}) evaluator.evaluate(t, frame);
  return 0;
}
