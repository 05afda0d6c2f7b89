// The package loader, as the runtime loads a package file (loadCharacter reads the file and calls
// loadCharacterPackage: the container and its entry names, the project.json manifest, the atlas
// table and pages, every transition). A package that loads is then evaluated at a few poses, as
// a game would: validation must have refused anything the per-frame code cannot handle.
#include <cstdint>

#include "fuzz_support.h"
#include "standee/runtime/character.h"
#include "standee/runtime/package.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace standee;
  auto asset = loadCharacterPackage(fuzz::text(data, size), "fuzz.stdpkg");
  if (!asset) {
    fuzz::require(!asset.error().message().empty(), "a refused package says why");
    return 0;
  }
  CharacterInstance instance(*asset);
  for (const ViewAngles pose : {ViewAngles{0, 0}, ViewAngles{22.5, 10}, ViewAngles{100, -5}, ViewAngles{337, 40}}) {
    const CharacterFrame& frame = instance.evaluate(pose);
    fuzz::require(frame.parts.size() == asset->project.parts.size(), "one state per part");
  }
  return 0;
}
