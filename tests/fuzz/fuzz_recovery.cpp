// The editor's recovery-file loader (EditDocument::parseRecovery: what loadRecovery runs on the
// file's text at start-up after a crash): the JSON envelope, the embedded project, the base64
// PNG masks. The project file it names is looked up on disk, so the seeds name none.
#include <cstdint>

#include "fuzz_support.h"
#include "standee/authoring/document/edit_document.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace standee;
  auto document = authoring::EditDocument::parseRecovery(fuzz::text(data, size), "fuzz.recovery.json");
  if (!document) fuzz::require(!document.error().message().empty(), "a refused recovery file says why");
  return 0;
}
