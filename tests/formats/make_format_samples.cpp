// Writes the format samples of tests/formats/ (README.md there): one small file per version of
// every format Standee reads, from the first part of the mannequin, and the goldens of what each
// old version migrates to. Run by the `regenerate_format_samples` target; the samples are
// committed, and only regenerated when a new version is added (old versions stay as they were).
//
//   make_format_samples SOURCE_DIR OUT_DIR
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "standee/authoring/build/package_export.h"
#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/animation_authoring.h"
#include "standee/authoring/document/document_commands.h"
#include "standee/authoring/document/edit_document.h"
#include "standee/runtime/character.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/package.h"
#include "standee/runtime/project_json.h"

namespace {

using namespace standee;
namespace fs = std::filesystem;

[[noreturn]] void die(const std::string& message) {
  std::fprintf(stderr, "make_format_samples: %s\n", message.c_str());
  std::exit(1);
}

void write(const fs::path& file, const std::string& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << bytes;
  if (!out) die("cannot write " + file.string());
  std::printf("%8zu bytes  %s\n", bytes.size(), file.c_str());
}

std::string asString(const std::vector<std::uint8_t>& bytes) { return {bytes.begin(), bytes.end()}; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) die("usage: make_format_samples SOURCE_DIR OUT_DIR");
  const fs::path source = argv[1], out = argv[2];
  const fs::path work = fs::temp_directory_path() / ("standee-format-samples-" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  fs::copy(source / "projects/mannequin/drawings", work / "drawings", fs::copy_options::recursive);
  auto mannequin = loadProject(source / "projects/mannequin/mannequin.json");
  if (!mannequin) die(mannequin.error().message());
  // The mouth alone: a small part (small samples fuzz fast) that has morphs and fades.
  Project project = mannequin->project;
  const Part* mouth = project.findPart("mouth");
  if (!mouth) die("the mannequin has no mouth part");
  project.parts = {*mouth};
  if (!project.lambdaZeroPart.empty()) project.lambdaZeroPart = "mouth";
  const fs::path projectFile = work / "sample.json";
  write(projectFile, projectToJson(project));

  // Project format v1 (the current one): the canonical text.
  write(out / "project/v1.json", projectToJson(project));

  // Build data: one transition file of each version, and what version 1 migrates to.
  const auto build = authoring::buildProject(project, projectFile, {});
  if (!build.errors.empty()) die(build.errors.front().message());
  auto built = loadBuiltCharacter(projectFile);
  if (!built) die(built.error().message());
  const TransitionData* morph = nullptr;
  for (const TransitionData& t : built->transitions) {
    // A morph integrated along the tree (the v2 default), so v1's least squares shows the difference.
    if (t.kind == TransitionKind::Morph && t.pieces[0].bdh.integration == BdhIntegration::kTree && !morph) morph = &t;
  }
  if (!morph) die("the sample part has no tree-integrated morph transition");
  write(out / "transition/v3.sdt", encodeTransition(*morph, 3));
  // Version 4: the committed version 3 sample with its pieces interpolated by ARAP (no BDH
  // data), so the two samples are one transition.
  auto v3 = readFileText(source / "tests/formats/transition/v3.sdt", std::uint64_t{1} << 30);
  if (!v3) die(v3.error().message());
  auto committed = decodeTransition(*v3, "v3.sdt");
  if (!committed) die(committed.error().message());
  TransitionData arap = *committed;
  for (MorphPiece& piece : arap.pieces) {
    piece.interpolation = PieceInterpolation::kArap;
    piece.bdh = {};
  }
  write(out / "transition/v4.sdt", encodeTransition(arap, 4));
  // Version 5: the committed version 3 sample with its rho tables, in both encodings.
  TransitionData tabulated = *committed;
  for (MorphPiece& piece : tabulated.pieces) piece.bdh.rhoTable = tabulateRho(piece.bdh);
  write(out / "transition/v5.sdt", encodeTransition(tabulated, 5));
  write(out / "transition/v5.runtime.sdt", encodeTransition(tabulated, 5, TransitionEncoding::kRuntime));
  // Version 6: the version 4 sample (ARAP pieces) with triangle weights (every third triangle of
  // each piece stiffened, as the build stiffens folding ones).
  TransitionData weighted = arap;
  for (MorphPiece& piece : weighted.pieces) {
    piece.arapWeights = Eigen::VectorXd::Ones(morphPieceMesh(weighted, piece, 0).triangleCount());
    for (Eigen::Index f = 0; f < piece.arapWeights.size(); f += 3) piece.arapWeights[f] = 4.0;
  }
  write(out / "transition/v6.sdt", encodeTransition(weighted, 6));
  write(out / "transition/v6.runtime.sdt", encodeTransition(weighted, 6, TransitionEncoding::kRuntime));
  for (std::uint32_t version : {1u, 2u}) {
    const std::string old = encodeTransition(*morph, version);
    const std::string name = "transition/v" + std::to_string(version);
    write(out / (name + ".sdt"), old);
    auto migrated = decodeTransition(old, name + ".sdt");
    if (!migrated) die(migrated.error().message());
    write(out / (name + ".migrated.sdt"), encodeTransition(*migrated));
  }

  // Packages: version 2 as exported, version 1 (one PNG per drawing, no atlas) of the same character.
  // Since version 5 an export is a version 5 package (transitions in the runtime encoding), so the
  // committed v2 sample (an export of its day) no longer comes out of this line byte for byte.
  auto package = authoring::exportPackage(projectFile);
  if (!package) die(package.error().message());
  write(out / "package/v5.stdpkg", *package);
  write(out / "package/v2.stdpkg", *package);
  auto entries = decodePackage(*package, "v2.stdpkg");
  if (!entries) die(entries.error().message());
  std::vector<PackageEntry> v1Entries;
  const PackageEntry* projectEntry = nullptr;
  for (const PackageEntry& e : *entries) {
    if (e.name.rfind("atlas/", 0) != 0) v1Entries.push_back(e);
    if (e.name == "project.json") projectEntry = &e;
  }
  if (!projectEntry) die("the package has no project.json");
  auto packaged = parseProject(projectEntry->bytes, "project.json");
  if (!packaged) die(packaged.error().message());
  for (std::size_t p = 0; p < packaged->project.parts.size(); ++p) {
    for (View view : kAllViews) {
      const PartView& pv = packaged->project.parts[p].view(view);
      if (!pv.absent) v1Entries.push_back({pv.drawing, asString(encodePng(built->drawing(static_cast<int>(p), view)))});
    }
  }
  write(out / "package/v1.stdpkg", encodePackage(v1Entries, 1));

  // Recovery file v1: the project with a changed ζ and one repainted joint mask. It names its
  // project relative to the folder it is in (the test points it at a copy of the sample).
  auto document = authoring::EditDocument::load(projectFile);
  if (!document) die(document.error().message());
  document->mutableProject().settings.zeta = 3.25;
  const auto& front = document->images(0, View::Front).drawing;
  if (!front) die("the sample part has no front drawing");
  Image mask(front->width, front->height);
  for (int y = 0; y < mask.height; ++y) {
    for (int x = 0; x < mask.width / 2; ++x) mask.pixel(x, y)[3] = 255;
  }
  document->setMask(0, View::Front, 0, mask);
  const fs::path recovery = work / "sample.json.recovery.json";
  if (Status s = document->writeRecovery(recovery); !s) die(s.error().message());
  std::string text = asString(*readFileBytes(recovery, 1u << 30));
  const std::string absolute = "\"" + fs::absolute(projectFile).string() + "\"";
  const auto at = text.find(absolute);
  if (at == std::string::npos) die("the recovery file does not name its project");
  text.replace(at, absolute.size(), "\"sample.json\"");
  write(out / "recovery/v1.recovery.json", text);
  write(out / "recovery/v1.migrated.json", projectToJson(document->project()));
  write(out / "recovery/v1.mask.png", asString(encodePng(mask)));

  // Project v2 and package v3 (issue 8): the same mouth with a second drawing in the front view
  // (the mouth open: its lower half dropped by two pixels) and a clip "talk" that swaps to it and
  // nods the mouth. Written only by animated projects; plain ones stay v1 / v2.
  {
    Project animated = project;
    const PartView& mouthFront = animated.parts[0].view(View::Front);
    auto closed = loadPng(work / mouthFront.drawing);
    if (!closed) die(closed.error().message());
    Image open(closed->width, closed->height + 2);
    for (int y = 0; y < closed->height; ++y) {
      const int to = y < closed->height / 2 ? y : y + 2;
      std::copy_n(closed->pixel(0, y), static_cast<std::size_t>(closed->width) * 4, open.pixel(0, to));
    }
    const Vec2 place = mouthFront.placement;
    if (Status s = authoring::setPartViewDrawings(animated, projectFile, "mouth", View::Front,
                                                  {{*closed, place}, {open, place}});
        !s)
      die(s.error().message());
    auto clip = authoring::addClip(animated, "talk", 0.5, ClipMode::Loop);
    if (!clip) die(clip.error().message());
    auto track = authoring::trackFor(animated, **clip, "mouth", View::Front, {place.x + closed->width / 2.0, place.y});
    if (!track) die(track.error().message());
    for (auto [time, value] : {std::pair{0.0, 0.0}, std::pair{0.25, 1.0}}) {
      if (Status k = authoring::setKey(**clip, **track, Channel::Drawing, {time, value, KeyInterpolation::Step}); !k)
        die(k.error().message());
    }
    if (Status k = authoring::setKey(**clip, **track, Channel::Rotation, {0.25, 4.0, KeyInterpolation::Smooth}); !k)
      die(k.error().message());
    write(projectFile, projectToJson(animated));
    write(out / "project/v2.json", projectToJson(animated));
    const auto animatedBuild = authoring::buildProject(animated, projectFile, {});
    if (!animatedBuild.errors.empty()) die(animatedBuild.errors.front().message());
    auto animatedPackage = authoring::exportPackage(projectFile);
    if (!animatedPackage) die(animatedPackage.error().message());
    write(out / "package/v3.stdpkg", *animatedPackage);

    // Recovery file v2: the animated project with a joint mask painted on its second drawing
    // (the open mouth), which a v1 file cannot name. The frame's drawing is a sample of its own.
    auto animatedDocument = authoring::EditDocument::load(projectFile);
    if (!animatedDocument) die(animatedDocument.error().message());
    authoring::MaskStroke stroke(*animatedDocument, 0, View::Front, 0, 1);
    if (!stroke.dab(open.width / 2.0, open.height / 2.0, open.width / 3.0, 1.0, false))
      die("the frame mask stroke missed the open mouth");
    const Image frameMask = stroke.mask();
    if (!stroke.commit(*animatedDocument, "paint joint")) die("the frame mask stroke changed nothing");
    const fs::path frameRecovery = work / "sample.json.recovery.json";
    if (Status s = animatedDocument->writeRecovery(frameRecovery); !s) die(s.error().message());
    std::string frameText = asString(*readFileBytes(frameRecovery, 1u << 30));
    const auto named = frameText.find(absolute);
    if (named == std::string::npos) die("the recovery file does not name its project");
    frameText.replace(named, absolute.size(), "\"sample.json\"");
    write(out / "recovery/v2.recovery.json", frameText);
    write(out / "recovery/v2.migrated.json", projectToJson(animatedDocument->project()));
    write(out / "recovery/v2.mask.png", asString(encodePng(frameMask)));
    write(out / "recovery/v2.frame.png", asString(encodePng(open)));
  }
  // Project v3 and package v4 (issue 21): the plain mouth with vertical parallax switched off, the
  // one setting version 3 adds. With it on (the default) a project is still written as v1.
  {
    Project level = project;
    level.settings.verticalParallax = false;
    write(projectFile, projectToJson(level));
    write(out / "project/v3.json", projectToJson(level));
    const auto levelBuild = authoring::buildProject(level, projectFile, {});
    if (!levelBuild.errors.empty()) die(levelBuild.errors.front().message());
    auto levelPackage = authoring::exportPackage(projectFile);
    if (!levelPackage) die(levelPackage.error().message());
    write(out / "package/v4.stdpkg", *levelPackage);
  }
  fs::remove_all(work);
  return 0;
}
