// The importers (layer folder, grid sheets, JSON atlases, OpenRaster) read the same character to
// the same layer stack; each one's bad inputs are refused with the file and the problem named;
// re-import keeps masks, pins and settings.
#include "standee/authoring/import/import_art.h"

#include <gtest/gtest.h>

#include <functional>

#include <nlohmann/json.hpp>

#include "psd_writer.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/document_commands.h"
#include "standee/authoring/document/edit_document.h"
#include "standee/authoring/document/project_edits.h"
#include "standee/authoring/document/project_files.h"
#include "standee/authoring/import/reimport.h"
#include "standee/authoring/import/zip_archive.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/project_json.h"
#include "test_support.h"

namespace standee::authoring {
namespace {

constexpr int kW = 40, kH = 32;

void fillRect(Image& image, int x, int y, int w, int h, std::array<std::uint8_t, 4> colour) {
  for (int j = y; j < y + h; ++j)
    for (int i = x; i < x + w; ++i) std::copy_n(colour.data(), 4, image.pixel(i, j));
}

// The test character: "body" in all eight views, "upper_arm" in all but the rear, a joint mask
// on body/front toward front_right. Shapes move with the view so every view differs.
Image bodyLayer(View v) {
  Image image(kW, kH);
  fillRect(image, 8 + viewIndex(v), 10, 14, 20, {200, 50, 40, 255});
  fillRect(image, 10 + viewIndex(v), 12, 3, 3, {250, 250, 250, 255});  // an eye, so rotation shows
  return image;
}
std::optional<Image> armLayer(View v) {
  if (v == View::Rear) return std::nullopt;
  Image image(kW, kH);
  fillRect(image, 26, 12 + viewIndex(v), 5, 9, {40, 60, 220, 200});
  return image;
}
Image bodyFrontMask() {
  Image image(kW, kH);
  fillRect(image, 16, 10, 6, 20, {255, 255, 255, 255});
  return image;
}

void writePng(const std::filesystem::path& path, const Image& image) {
  std::filesystem::create_directories(path.parent_path());
  ASSERT_TRUE(writeFileAtomic(path, encodePng(image)).ok());
}

void makeLayerFolder(const std::filesystem::path& dir) {
  for (View v : kAllViews) {
    writePng(dir / "body" / (std::string(viewName(v)) + ".png"), bodyLayer(v));
    if (auto arm = armLayer(v)) writePng(dir / "upper_arm" / (std::string(viewName(v)) + ".png"), *arm);
  }
  writePng(dir / "body" / "front.joint-front_right.png", bodyFrontMask());
}

Image crop(const Image& image, int x, int y, int w, int h) { return standee::crop(image, PixelRect{x, y, w, h}); }

void expectSameStack(const LayerStack& expected, const LayerStack& actual, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(actual.canvasWidth, expected.canvasWidth);
  ASSERT_EQ(actual.canvasHeight, expected.canvasHeight);
  ASSERT_EQ(actual.parts.size(), expected.parts.size());
  for (std::size_t p = 0; p < expected.parts.size(); ++p) {
    const PartLayers& a = expected.parts[p];
    const PartLayers* b = nullptr;
    for (const PartLayers& candidate : actual.parts)
      if (candidate.name == a.name) b = &candidate;
    ASSERT_NE(b, nullptr) << a.name;
    for (View v : kAllViews) {
      const auto& x = a.views[static_cast<std::size_t>(viewIndex(v))];
      const auto& y = b->views[static_cast<std::size_t>(viewIndex(v))];
      ASSERT_EQ(x.has_value(), y.has_value()) << a.name << " " << viewName(v);
      if (!x) continue;
      EXPECT_EQ(x->rect, y->rect) << a.name << " " << viewName(v);
      EXPECT_TRUE(x->drawing == y->drawing) << a.name << " " << viewName(v);
      for (std::size_t s = 0; s < 2; ++s) EXPECT_EQ(x->jointMasks[s].has_value(), y->jointMasks[s].has_value());
    }
  }
}

LayerStack referenceStack(const test::TempDir& dir) {
  makeLayerFolder(dir / "layers");
  auto art = readArt(dir / "layers");
  EXPECT_TRUE(art.ok()) << art.error().message();
  return art ? art->stack : LayerStack{};
}

// ---- Names -----------------------------------------------------------------------------------------

TEST(ArtNames, PatternsReadPartViewFrameAndJointSuffix) {
  auto a = matchArtName("{part}_{view}", "upper_arm_front_right.png");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->part, "upper_arm");
  EXPECT_EQ(a->view, View::FrontRight);
  auto b = matchArtName("{part}/{view}/{frame}", "Head/REAR_LEFT/0012");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->part, "Head");
  EXPECT_EQ(b->view, View::RearLeft);
  EXPECT_EQ(b->frame, 12);
  auto c = matchArtName("{*} ({part}) {view}", "walk.aseprite (hand) left");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->part, "hand");
  EXPECT_EQ(c->view, View::Left);
  auto d = matchArtName("{part}/{view}", "body/front.joint-front_right");
  ASSERT_TRUE(d);
  ASSERT_TRUE(d->jointToward);
  EXPECT_EQ(*d->jointToward, View::FrontRight);
  EXPECT_FALSE(matchArtName("{part}/{view}", "body/sideways"));
  EXPECT_FALSE(matchArtName("{part}/{view}", "bo dy/front"));
  EXPECT_FALSE(checkNamePattern("{part}/{part}"));
  EXPECT_FALSE(checkNamePattern("{part}/{vew}"));
  EXPECT_FALSE(checkNamePattern("{part}"));
}

// ---- Grid sheets -----------------------------------------------------------------------------------

Image gridSheet(const std::function<std::optional<Image>(View)>& layer, int columns) {
  Image sheet(kW * columns, kH * kViewCount);
  for (View v : kAllViews) {
    auto cell = layer(v);
    if (!cell) continue;
    for (int c = 0; c < columns; ++c)
      for (int y = 0; y < kH; ++y) std::copy_n(cell->pixel(0, y), kW * 4, sheet.pixel(c * kW, viewIndex(v) * kH + y));
  }
  return sheet;
}

TEST(ImportArt, GridSheetsReadTheSameCharacterAsTheLayerFolder) {
  test::TempDir dir;
  const LayerStack reference = referenceStack(dir);
  writePng(dir / "sheets" / "body.png", gridSheet([](View v) { return bodyLayer(v); }, 3));
  writePng(dir / "sheets" / "upper_arm.png", gridSheet(armLayer, 3));
  Image masks(kW * 3, kH * kViewCount);
  const Image mask = bodyFrontMask();
  for (int y = 0; y < kH; ++y) std::copy_n(mask.pixel(0, y), kW * 4, masks.pixel(0, y));
  writePng(dir / "sheets" / "body.joint-next.png", masks);
  ImportOptions options;
  options.gridColumns = 3;
  auto art = readArt(dir / "sheets", options);
  ASSERT_TRUE(art.ok()) << art.error().message();
  EXPECT_EQ(art->format, ArtFormat::GridSheets);
  expectSameStack(reference, art->stack, "grid");
  EXPECT_EQ(art->extraFrames, 2 * 8 + 2 * 7);  // columns 1 and 2 of every drawn row
  for (const PartLayers& part : art->stack.parts)
    for (View v : kAllViews)
      EXPECT_EQ(part.frames[static_cast<std::size_t>(viewIndex(v))].size(),
                part.views[static_cast<std::size_t>(viewIndex(v))] ? 2u : 0u);
  EXPECT_EQ(art->masksFound, 1);
  // Cells that are not square need the column count; a height that is not 8 rows is refused.
  auto square = readArt(dir / "sheets" / "body.png");
  ASSERT_FALSE(square.ok());
  EXPECT_NE(square.error().message().find("--grid"), std::string::npos) << square.error().message();
  writePng(dir / "bad" / "body.png", Image(30, 50));
  auto bad = readArt(dir / "bad" / "body.png");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message().find("multiple of 8"), std::string::npos);
  EXPECT_NE(bad.error().message().find("body.png"), std::string::npos);
}

// Several sheets dropped on the editor at once: exactly those of the folder, one part each.
TEST(ImportArt, GridSheetsChosenFromAFolderAreTheOnlyOnesRead) {
  test::TempDir dir;
  writePng(dir / "sheets" / "body.png", gridSheet([](View v) { return bodyLayer(v); }, 3));
  writePng(dir / "sheets" / "upper_arm.png", gridSheet(armLayer, 3));
  writePng(dir / "sheets" / "tail.png", gridSheet([](View v) { return bodyLayer(v); }, 3));
  ImportOptions options;
  options.gridColumns = 3;
  options.sheets = {dir / "sheets" / "body.png", dir / "sheets" / "tail.png"};
  auto art = readArt(dir / "sheets", options);
  ASSERT_TRUE(art.ok()) << art.error().message();
  ASSERT_EQ(art->stack.parts.size(), 2u);
  EXPECT_EQ(art->stack.parts[0].name, "body");
  EXPECT_EQ(art->stack.parts[1].name, "tail");
  options.sheets.push_back(dir / "sheets" / "notes.txt");
  auto refused = readArt(dir / "sheets", options);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message().find("notes.txt: not a sprite sheet"), std::string::npos)
      << refused.error().message();
}

TEST(ImportArt, GridSheetWithAGapBetweenFramesIsRefused) {
  Image sheet = gridSheet([](View v) { return bodyLayer(v); }, 3);
  // Clear column 1 of the front row: frames 0 and 2 are drawn, 1 is missing.
  fillRect(sheet, kW, 0, kW, kH, {0, 0, 0, 0});
  ImportOptions options;
  options.gridColumns = 3;
  auto art = readGridSheet(sheet, "body", "body.png", nullptr, nullptr, options);
  ASSERT_FALSE(art.ok());
  EXPECT_NE(art.error().message().find("frame 1 is missing"), std::string::npos) << art.error().message();
}

// ---- Atlases -----------------------------------------------------------------------------------------

// Packs every drawing and the mask of the reference character into one sheet, trimmed (and the
// arm frames rotated, as TexturePacker does), and writes the atlas in the array or object layout.
void makeAtlas(const std::filesystem::path& dir, bool arrayLayout, const std::string& separator = "/") {
  struct Sprite {
    std::string name;
    Image canvas;
    bool rotate;
  };
  std::vector<Sprite> sprites;
  for (View v : kAllViews) {
    sprites.push_back({"body" + separator + std::string(viewName(v)) + ".png", bodyLayer(v), false});
    if (auto arm = armLayer(v)) sprites.push_back({"upper_arm" + separator + std::string(viewName(v)), *arm, true});
  }
  sprites.push_back({"body" + separator + "front.joint-front_right.png", bodyFrontMask(), false});
  Image sheet(256, 256);
  nlohmann::json frames = arrayLayout ? nlohmann::json::array() : nlohmann::json::object();
  int x = 0, y = 0, rowHeight = 0;
  for (const Sprite& s : sprites) {
    const PixelRect r = opaqueBounds(s.canvas);
    const int w = s.rotate ? r.height : r.width, h = s.rotate ? r.width : r.height;
    if (x + w > sheet.width) {
      x = 0;
      y += rowHeight + 1;
      rowHeight = 0;
    }
    for (int sy = 0; sy < r.height; ++sy)
      for (int sx = 0; sx < r.width; ++sx) {
        const int ix = s.rotate ? x + (r.height - 1 - sy) : x + sx, iy = s.rotate ? y + sx : y + sy;
        std::copy_n(s.canvas.pixel(r.x + sx, r.y + sy), 4, sheet.pixel(ix, iy));
      }
    nlohmann::json frame = {{"frame", {{"x", x}, {"y", y}, {"w", r.width}, {"h", r.height}}},
                            {"rotated", s.rotate},
                            {"trimmed", true},
                            {"spriteSourceSize", {{"x", r.x}, {"y", r.y}, {"w", r.width}, {"h", r.height}}},
                            {"sourceSize", {{"w", kW}, {"h", kH}}}};
    if (arrayLayout) {
      frame["filename"] = s.name;
      frames.push_back(frame);
    } else {
      frames[s.name] = frame;
    }
    x += w + 1;
    rowHeight = std::max(rowHeight, h);
  }
  writePng(dir / "sheet.png", sheet);
  nlohmann::json root = {{"frames", frames}, {"meta", {{"image", "sheet.png"}, {"size", {{"w", 256}, {"h", 256}}}}}};
  test::writeText(dir / "atlas.json", root.dump(1));
}

TEST(ImportArt, AtlasesInBothLayoutsReadTheSameCharacterAsTheLayerFolder) {
  test::TempDir dir;
  const LayerStack reference = referenceStack(dir);
  makeAtlas(dir / "array", true);
  makeAtlas(dir / "object", false, "_");
  for (const char* layout : {"array", "object"}) {
    auto art = readArt(dir / layout / "atlas.json");
    ASSERT_TRUE(art.ok()) << art.error().message();
    EXPECT_EQ(art->format, ArtFormat::Atlas);
    expectSameStack(reference, art->stack, layout);
    EXPECT_EQ(art->masksFound, 1);
  }
  EXPECT_EQ(readArt(dir / "object" / "atlas.json")->patternUsed, "{part}_{view}");
}

struct AtlasCase {
  const char* name;
  std::function<void(nlohmann::json&)> damage;
  const char* expected;
};

TEST(ImportArt, BadAtlasesAreRefusedWithTheFrameNamed) {
  const std::vector<AtlasCase> cases = {
      {"overlapping rects",
       [](nlohmann::json& j) {
         j["frames"][1]["frame"]["x"] = j["frames"][0]["frame"]["x"].get<int>() + 1;
         j["frames"][1]["frame"]["y"] = j["frames"][0]["frame"]["y"];
       },
       "overlaps frame"},
      {"rect outside the image", [](nlohmann::json& j) { j["frames"][2]["frame"]["x"] = 250; }, "lies outside the"},
      {"missing frame",
       [](nlohmann::json& j) {
         for (auto& f : j["frames"]) f["filename"] = f["filename"].get<std::string>() + "/0";
         j["frames"][2]["filename"] = "body/front_right/1";
       },
       "frame 0 is missing"},
      {"mixed canvases", [](nlohmann::json& j) { j["frames"][3]["sourceSize"]["w"] = 99; }, "canvas"},
      {"no frames", [](nlohmann::json& j) { j.erase("frames"); }, "\"frames\""},
      {"hostile image path", [](nlohmann::json& j) { j["meta"]["image"] = "../../etc/sheet.png"; }, "beside or below"},
      {"nothing named",
       [](nlohmann::json& j) {
         for (auto& f : j["frames"]) f["filename"] = "sprite";
       },
       "give a name pattern"},
      // Found by fuzz_atlas: json::value() threw on a field of another type and aborted the import.
      {"rotated not a bool", [](nlohmann::json& j) { j["frames"][1]["rotated"] = 20; },
       "rotated: must be true or false"},
  };
  test::TempDir dir;
  makeAtlas(dir.path(), true);
  const auto original = nlohmann::json::parse(test::readText(dir / "atlas.json"));
  // In the sheet, frames 0 and 1 sit side by side, so shifting frame 1 by one pixel overlaps 0;
  // renaming frame 2 (body/front_right) to its frame 1 leaves that part-view without a frame 0.
  for (const AtlasCase& c : cases) {
    SCOPED_TRACE(c.name);
    nlohmann::json damaged = original;
    c.damage(damaged);
    test::writeText(dir / "bad.json", damaged.dump());
    auto art = readArt(dir / "bad.json");
    ASSERT_FALSE(art.ok());
    EXPECT_NE(art.error().message().find(c.expected), std::string::npos) << art.error().message();
    EXPECT_NE(art.error().message().find("bad.json"), std::string::npos) << art.error().message();
  }
  // Two frames sharing one rectangle (a packer's alias of identical sprites) are fine.
  nlohmann::json aliased = original;
  auto alias = aliased["frames"][0];
  alias["filename"] = "ghost/front.png";
  aliased["frames"].push_back(alias);
  test::writeText(dir / "alias.json", aliased.dump());
  auto art = readArt(dir / "alias.json");
  ASSERT_TRUE(art.ok()) << art.error().message();
  EXPECT_EQ(art->stack.parts.size(), 3u);
}

// ---- OpenRaster --------------------------------------------------------------------------------------

std::vector<std::uint8_t> bytesOf(const std::string& text) { return {text.begin(), text.end()}; }

// The reference character as Krita lays it out: a group per part, a layer per view, layers
// stored at their opaque bounds with x/y offsets, the arm on top.
std::vector<std::uint8_t> makeOra(const std::string& extraLayer = "",
                                  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> extraFiles = {}) {
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> files = {{"mimetype", bytesOf("image/openraster")}};
  std::string arm = "<stack name=\"upper_arm\">", body = "<stack name=\"body\">";
  for (View v : kAllViews) {
    for (int part = 0; part < 2; ++part) {
      std::optional<Image> canvas = part == 0 ? std::optional<Image>(bodyLayer(v)) : armLayer(v);
      if (!canvas) continue;
      const PixelRect r = opaqueBounds(*canvas);
      const std::string src = "data/" + std::to_string(part) + std::string(viewName(v)) + ".png";
      files.emplace_back(src, encodePng(crop(*canvas, r.x, r.y, r.width, r.height)));
      (part == 0 ? body : arm) += "<layer name=\"" + std::string(viewName(v)) + "\" src=\"" + src + "\" x=\"" +
                                  std::to_string(r.x) + "\" y=\"" + std::to_string(r.y) + "\"/>";
    }
  }
  files.emplace_back("data/mask.png", encodePng(bodyFrontMask()));
  body += "<layer name=\"front.joint-front_right\" src=\"data/mask.png\"/>";
  const std::string stack = "<?xml version=\"1.0\"?><image w=\"" + std::to_string(kW) + "\" h=\"" + std::to_string(kH) +
                            "\"><stack>" + extraLayer + arm + "</stack>" + body + "</stack></stack></image>";
  files.emplace_back("stack.xml", bytesOf(stack));
  for (auto& f : extraFiles) files.push_back(std::move(f));
  return writeStoredZip(files);
}

TEST(ImportArt, OpenRasterReadsTheSameCharacterAsTheLayerFolder) {
  test::TempDir dir;
  const LayerStack reference = referenceStack(dir);
  auto art = readOpenRasterBytes(makeOra(), "character.ora");
  ASSERT_TRUE(art.ok()) << art.error().message();
  expectSameStack(reference, art->stack, "ora");
  EXPECT_EQ(art->patternUsed, "{part}/{view}");
  // Stack order sets the first draw order: the body (lower in the stack) comes first.
  ASSERT_EQ(art->stack.parts.size(), 2u);
  EXPECT_EQ(art->stack.parts[0].name, "body");
}

TEST(ImportArt, OpenRasterWrittenWithDeflateAsKritaDoes) {
  const auto file = test::sourceDir() / "tests" / "data" / "import" / "deflated.ora";
  auto bytes = readFileBytes(file, 1 << 20);
  ASSERT_TRUE(bytes.ok());
  auto archive = ZipArchive::open(*bytes, "deflated.ora");
  ASSERT_TRUE(archive.ok()) << archive.error().message();
  ASSERT_NE(archive->find("stack.xml"), nullptr);
  EXPECT_EQ(archive->find("stack.xml")->method, 8);
  auto art = readArt(file);
  ASSERT_TRUE(art.ok()) << art.error().message();
  ASSERT_EQ(art->stack.parts.size(), 2u);
  EXPECT_EQ(art->stack.parts[0].name, "body");  // bottom of the stack first
  const auto& front = art->stack.parts[0].views[0];
  ASSERT_TRUE(front);
  EXPECT_EQ(front->rect, (PixelRect{5, 8, 6, 10}));  // layer at (3,6), its box from (2,2) to (8,12)
  EXPECT_EQ(front->drawing.pixel(0, 0)[0], 200);
  const auto& hat = art->stack.parts[1].views[0];
  ASSERT_TRUE(hat);
  EXPECT_EQ(hat->rect, (PixelRect{5, 1, 6, 3}));
  bool hiddenWarned = false, sketchIgnored = false;
  for (const Warning& w : art->warnings) {
    hiddenWarned =
        hiddenWarned || w.message().find("1 hidden layers imported anyway: \"body/front_right\"") != std::string::npos;
    sketchIgnored = sketchIgnored || w.message().find("sketch & notes") != std::string::npos;
  }
  EXPECT_TRUE(hiddenWarned);
  EXPECT_TRUE(sketchIgnored);
}

TEST(ImportArt, HostileOrDamagedOpenRasterFilesAreRefused) {
  struct Case {
    const char* name;
    std::vector<std::uint8_t> bytes;
    const char* expected;
  };
  std::vector<Case> cases;
  cases.push_back({"climbing entry", makeOra("", {{"../evil.png", bytesOf("x")}}), "climbs out"});
  cases.push_back({"absolute entry", makeOra("", {{"/etc/evil", bytesOf("x")}}), "absolute path"});
  cases.push_back({"backslash entry", makeOra("", {{"data\\evil", bytesOf("x")}}), "backslash"});
  cases.push_back({"no stack", writeStoredZip({{"mimetype", bytesOf("image/openraster")}}), "no stack.xml"});
  cases.push_back({"wrong mimetype", writeStoredZip({{"mimetype", bytesOf("application/zip")}}), "mimetype"});
  cases.push_back({"not a zip", bytesOf("PK but not really a zip archive at all"), "not a zip"});
  cases.push_back(
      {"doctype", writeStoredZip({{"stack.xml", bytesOf("<!DOCTYPE x [<!ENTITY a \"b\">]><image/>")}}), "DOCTYPE"});
  cases.push_back(
      {"unclosed xml", writeStoredZip({{"stack.xml", bytesOf("<image w=\"4\" h=\"4\"><stack>")}}), "not closed"});
  cases.push_back(
      {"missing layer image", makeOra("<layer name=\"body/left\" src=\"data/none.png\"/>"), "is not in the file"});
  {
    // A PNG header that claims 20000 x 20000: refused from the header, before decoding.
    std::vector<std::uint8_t> png = encodePng(Image(2, 2));
    const std::uint32_t side = 20000;
    for (int k = 0; k < 2; ++k)
      for (int b = 0; b < 4; ++b) png[16 + 4 * k + b] = static_cast<std::uint8_t>(side >> (24 - 8 * b));
    cases.push_back({"huge layer",
                     makeOra("<layer name=\"extra/front\" src=\"data/huge.png\"/>", {{"data/huge.png", png}}),
                     "20000"});
  }
  {
    // A symbolic link entry (Unix host, S_IFLNK in the external attributes).
    auto zip = writeStoredZip({{"stack.xml", bytesOf("<image/>")}, {"link", bytesOf("/etc/passwd")}});
    const std::size_t directory = [&] {
      for (std::size_t i = zip.size() - 22;; --i)
        if (zip[i] == 0x50 && zip[i + 1] == 0x4b && zip[i + 2] == 5 && zip[i + 3] == 6)
          return static_cast<std::size_t>(zip[i + 16] | zip[i + 17] << 8 | zip[i + 18] << 16 | zip[i + 19] << 24);
    }();
    std::size_t second = directory + 46 + 9;  // after the first entry ("stack.xml")
    zip[second + 5] = 3;                      // made by: Unix
    zip[second + 40] = 0xFF;                  // external attributes: 0120777 << 16
    zip[second + 41] = 0xA1;
    cases.push_back({"symlink entry", zip, "symbolic link"});
  }
  {
    auto zip = makeOra();
    zip[40] ^= 0xFF;  // inside the first entry's data ("image/openraster" at bytes 38-53)
    cases.push_back({"damaged entry", zip, "CRC mismatch"});
  }
  {
    auto zip = makeOra();
    zip.resize(zip.size() / 2);
    cases.push_back({"truncated", zip, "not a zip"});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    auto art = readOpenRasterBytes(c.bytes, "hostile.ora");
    ASSERT_FALSE(art.ok());
    EXPECT_NE(art.error().message().find(c.expected), std::string::npos) << art.error().message();
    EXPECT_NE(art.error().message().find("hostile.ora"), std::string::npos) << art.error().message();
  }
}

// ---- Writing a project, and re-import ------------------------------------------------------------------

// ---- Photoshop ---------------------------------------------------------------------------------------

// The reference character as Photoshop lays it out: a group per part, a layer per view at its
// opaque bounds, the arm's group on top; the joint mask a layer of the body's group.
std::vector<test::PsdLayer> psdCharacter() {
  std::vector<test::PsdLayer> body, arm;
  for (View v : kAllViews) {
    for (int part = 0; part < 2; ++part) {
      std::optional<Image> canvas = part == 0 ? std::optional<Image>(bodyLayer(v)) : armLayer(v);
      if (!canvas) continue;
      const PixelRect r = opaqueBounds(*canvas);
      test::PsdLayer layer;
      layer.name = std::string(viewName(v));
      layer.pixels = crop(*canvas, r.x, r.y, r.width, r.height);
      layer.left = r.x;
      layer.top = r.y;
      (part == 0 ? body : arm).push_back(layer);
    }
  }
  test::PsdLayer mask;
  mask.name = "front.joint-front_right";
  mask.pixels = bodyFrontMask();
  body.push_back(mask);
  std::vector<test::PsdLayer> all = test::psdGroup("body", body);
  for (test::PsdLayer& layer : test::psdGroup("upper_arm", arm)) all.push_back(layer);
  return all;
}

TEST(ImportArt, PhotoshopReadsTheSameCharacterAsTheLayerFolderAtEveryDepthAndCompression) {
  test::TempDir dir;
  const LayerStack reference = referenceStack(dir);
  for (int depth : {8, 16}) {
    for (int compression : {0, 1, 2, 3}) {
      for (bool lr16 : {false, true}) {
        if (lr16 && depth != 16) continue;
        test::PsdOptions options;
        options.depth = depth;
        options.compression = compression;
        options.lr16 = lr16;
        const std::string what =
            std::to_string(depth) + "-bit, compression " + std::to_string(compression) + (lr16 ? ", Lr16" : "");
        auto art = readPsdBytes(test::writePsd(kW, kH, psdCharacter(), options), "character.psd");
        ASSERT_TRUE(art.ok()) << what << ": " << art.error().message();
        expectSameStack(reference, art->stack, what);
        EXPECT_EQ(art->patternUsed, "{part}/{view}");
        ASSERT_EQ(art->stack.parts.size(), 2u);
        EXPECT_EQ(art->stack.parts[0].name, "body") << "the lower group is drawn first";
        EXPECT_EQ(art->masksFound, 1);
      }
    }
  }
}

TEST(ImportArt, PhotoshopLayersNamedWithoutGroupsOpacityVisibilityAndMasks) {
  // Flat layers named "<part>_<view>"; a hidden layer is imported (and said so); a group at half
  // opacity halves its layers' alpha; a user mask cuts a layer; a vector mask is reported.
  std::vector<test::PsdLayer> layers;
  for (View v : {View::Front, View::Right}) {
    test::PsdLayer layer;
    layer.name = "body_" + std::string(viewName(v));
    layer.pixels = bodyLayer(v);
    layer.hidden = v == View::Right;
    layers.push_back(layer);
  }
  test::PsdLayer masked;
  masked.name = "arm_front";
  masked.pixels = *armLayer(View::Front);
  masked.mask = Image(kW, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < 28; ++x) masked.mask->pixel(x, y)[0] = 255;  // keeps x < 28 of the arm (26..30)
  masked.extraKey = "vmsk";
  layers.push_back(masked);
  test::PsdLayer faint;
  faint.name = "front";
  faint.pixels = *armLayer(View::Right);
  for (test::PsdLayer& layer : test::psdGroup("tail", {faint}, false, 128)) layers.push_back(layer);
  auto art = readPsdBytes(test::writePsd(kW, kH, layers), "flat.psd");
  ASSERT_TRUE(art.ok()) << art.error().message();
  EXPECT_EQ(art->patternUsed, "{part}_{view}");
  ASSERT_EQ(art->stack.parts.size(), 2u) << "\"tail/front\" does not match {part}_{view}";
  const PartLayers* arm = nullptr;
  for (const PartLayers& part : art->stack.parts)
    if (part.name == "arm") arm = &part;
  ASSERT_NE(arm, nullptr);
  EXPECT_EQ(arm->views[0]->rect.width, 2) << "the mask keeps columns 26 and 27";
  std::string warnings;
  for (const Warning& w : art->warnings) warnings += w.message() + "\n";
  EXPECT_NE(warnings.find("1 hidden layers imported anyway: \"body_right\""), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("vector mask"), std::string::npos) << warnings;
  // The group's opacity, by the pattern that reads it.
  ImportOptions grouped;
  grouped.namePattern = "{part}/{view}";
  auto tail = readPsdBytes(test::writePsd(kW, kH, layers), "flat.psd", grouped);
  ASSERT_TRUE(tail.ok()) << tail.error().message();
  ASSERT_EQ(tail->stack.parts.size(), 1u);
  const Image& faintDrawing = tail->stack.parts[0].views[0]->drawing;
  EXPECT_NEAR(faintDrawing.pixel(0, 0)[3], 200 * 128 / 255, 1);
}

TEST(ImportArt, HostileOrUnsupportedPhotoshopFilesAreRefusedWithTheProblemNamed) {
  const auto refused = [](const std::vector<std::uint8_t>& bytes, const std::string& fragment) {
    auto art = readPsdBytes(bytes, "bad.psd");
    ASSERT_FALSE(art.ok()) << "expected a refusal with \"" << fragment << "\"";
    EXPECT_NE(art.error().message().find("bad.psd"), std::string::npos) << art.error().message();
    EXPECT_NE(art.error().message().find(fragment), std::string::npos) << art.error().message();
  };
  const std::vector<std::uint8_t> good = test::writePsd(kW, kH, psdCharacter());
  test::PsdOptions psb;
  psb.version = 2;
  refused(test::writePsd(kW, kH, psdCharacter(), psb), "PSB");
  test::PsdOptions cmyk;
  cmyk.colourMode = 4;
  refused(test::writePsd(kW, kH, psdCharacter(), cmyk), "CMYK colour mode");
  test::PsdOptions deep;
  deep.depth = 32;
  refused(test::writePsd(kW, kH, psdCharacter(), deep), "32 bits per channel");
  refused(test::writePsd(9000, 4, {}), "larger than 8192");
  refused({good.begin(), good.begin() + 20}, "cut short");
  // Every prefix of a good file is refused or read, never more.
  for (std::size_t n = 0; n < good.size(); n += 7)
    (void)readPsdBytes({good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n)}, "cut.psd");
  // Adjustment layers and clipping masks change the picture: refused, the layer named.
  std::vector<test::PsdLayer> adjusted = psdCharacter();
  test::PsdLayer levels;
  levels.name = "levels";
  levels.extraKey = "levl";
  adjusted.insert(adjusted.end() - 1, levels);  // inside the arm's group
  refused(test::writePsd(kW, kH, adjusted), "layer \"upper_arm/levels\"");
  std::vector<test::PsdLayer> clipped = psdCharacter();
  clipped[clipped.size() - 2].clipped = true;
  refused(test::writePsd(kW, kH, clipped), "clipping mask");
  // Groups nested 70 deep.
  std::vector<test::PsdLayer> nested = {psdCharacter()[1]};
  for (int level = 0; level < 70; ++level) nested = test::psdGroup("g" + std::to_string(level), nested);
  refused(test::writePsd(kW, kH, nested), "nested more than 64");
  // A layer count over the limit, and channel lengths past the end of the file.
  std::vector<std::uint8_t> many = good;
  const std::size_t countAt = 26 + 4 + 4 + 4 + 4;  // header, 2 empty sections, section and info lengths
  many[countAt] = 0x7F;
  many[countAt + 1] = 0xFF;
  refused(many, "more than 4096");
  std::vector<std::uint8_t> longChannel = good;
  const std::size_t firstChannelLength = countAt + 2 + 16 + 2 + 2;  // count, rect, channel count, channel id
  longChannel[firstChannelLength] = 0x7F;
  refused(longChannel, "longer than");
  // A flattened document and a PSD without a matching layer.
  refused(test::writePsd(kW, kH, {}), "no layers");
}

TEST(ImportArt, PhotoshopFilesWrittenByImageMagickAreRead) {
  // tests/data/import/imagemagick.psd (make_imagemagick_psd.sh): flat layers "body/front",
  // "upper_arm/front", "body/right", "upper_arm/right", 8-bit RGB, RLE.
  auto art = readArt(std::filesystem::path(STANDEE_TEST_DATA_DIR) / "import" / "imagemagick.psd");
  ASSERT_TRUE(art.ok()) << art.error().message();
  EXPECT_EQ(art->format, ArtFormat::Psd);
  ASSERT_EQ(art->stack.parts.size(), 2u);
  for (const PartLayers& part : art->stack.parts) {
    for (View v : {View::Front, View::Right}) {
      const auto& layer = part.views[static_cast<std::size_t>(viewIndex(v))];
      ASSERT_TRUE(layer.has_value()) << part.name << " " << viewName(v);
      const Image expected = part.name == "body" ? bodyLayer(v) : *armLayer(v);
      const PixelRect r = opaqueBounds(expected);
      EXPECT_EQ(layer->rect, r) << part.name << " " << viewName(v);
      EXPECT_TRUE(layer->drawing == crop(expected, r.x, r.y, r.width, r.height)) << part.name << " " << viewName(v);
    }
  }
}

// The PSD fuzzer's seeds (tests/fuzz/seeds/psd) are this writer's output for the test
// character: regenerated with STANDEE_WRITE_PSD_SEEDS=1, checked against the writer otherwise.
TEST(PsdSeeds, AreTheWritersOutput) {
  const std::filesystem::path folder = test::sourceDir() / "tests" / "fuzz" / "seeds" / "psd";
  test::PsdOptions zip16;
  zip16.depth = 16;
  zip16.compression = 3;
  zip16.lr16 = true;
  const std::vector<std::pair<std::string, std::vector<std::uint8_t>>> seeds = {
      {"character_rle8.psd", test::writePsd(kW, kH, psdCharacter())},
      {"character_zip16_lr16.psd", test::writePsd(kW, kH, psdCharacter(), zip16)}};
  for (const auto& [name, bytes] : seeds) {
    if (std::getenv("STANDEE_WRITE_PSD_SEEDS")) {
      std::filesystem::create_directories(folder);
      ASSERT_TRUE(writeFileAtomic(folder / name, std::string(bytes.begin(), bytes.end())).ok());
    }
    EXPECT_EQ(test::readText(folder / name), std::string(bytes.begin(), bytes.end()))
        << name << " differs from the writer's output: run this test with STANDEE_WRITE_PSD_SEEDS=1";
  }
}

TEST(ImportArt, EveryFormatWritesAProjectThatLoads) {
  test::TempDir dir;
  makeLayerFolder(dir / "layers");
  makeAtlas(dir / "atlas", true);
  test::writeText(dir / "x.txt", "");
  auto ora = makeOra();
  ASSERT_TRUE(writeFileAtomic(dir / "character.ora", std::string(ora.begin(), ora.end())).ok());
  ASSERT_TRUE(writeFileAtomic(dir / "character.psd",
                              [] {
                                const auto psd = test::writePsd(kW, kH, psdCharacter());
                                return std::string(psd.begin(), psd.end());
                              }())
                  .ok());
  for (const auto& source :
       {dir / "layers", dir / "atlas" / "atlas.json", dir / "character.ora", dir / "character.psd"}) {
    SCOPED_TRACE(source.string());
    const auto target = dir / ("out-" + source.stem().string()) / "character.json";
    auto imported = importArt(source, target);
    ASSERT_TRUE(imported.ok()) << imported.error().message();
    auto document = EditDocument::load(target);
    ASSERT_TRUE(document.ok()) << document.error().message();
    EXPECT_TRUE(document->problems().empty());
    EXPECT_EQ(document->project().parts.size(), 2u);
    EXPECT_FALSE(document->project().parts[0].view(View::Front).jointMasks[1].empty());
  }
  auto unknown = readArt(dir / "x.txt");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message().find("not an importable source"), std::string::npos);
}

TEST(Reimport, ChangedArtKeepsMasksPinsAndSettingsAndIsOneUndoStep) {
  test::TempDir dir;
  makeLayerFolder(dir / "layers");
  const auto projectFile = dir / "project" / "character.json";
  ASSERT_TRUE(importArt(dir / "layers", projectFile).ok());
  auto loaded = EditDocument::load(projectFile);
  ASSERT_TRUE(loaded.ok());
  EditDocument& document = *loaded;
  // The artist's work: λ and a pin on the body, and a mask stroke toward front_left.
  ASSERT_TRUE(editProject(document, "tune", [](Project& p) {
    p.parts[0].view(View::Front).lambda = 0.75;
    p.parts[0].view(View::Front).lambdaOverride = true;
    p.parts[0].pins.push_back({{View::Front, View::FrontRight}, {Vec2{4, 6}, Vec2{4, 6}}});
    return true;
  }));
  MaskStroke stroke(document, 0, View::Front, 0);
  ASSERT_TRUE(stroke.dab(3, 5, 1.5, 1.0, false));
  ASSERT_TRUE(stroke.commit(document, "paint"));
  ASSERT_TRUE(document.save().ok());
  const Image maskBefore = *document.images(0, View::Front).jointMasks[0];
  const Vec2 placementBefore = document.project().parts[0].view(View::Front).placement;

  // New art: the body's front moved 3 px right and 2 px down on the canvas and gained a pixel;
  // the rear of the arm appears; a new part "tail"; the arm's left view is gone.
  const auto layers2 = dir / "layers2";
  std::filesystem::copy(dir / "layers", layers2, std::filesystem::copy_options::recursive);
  Image moved(kW, kH);
  const Image front = bodyLayer(View::Front);
  for (int y = 0; y + 2 < kH; ++y)
    for (int x = 0; x + 3 < kW; ++x) std::copy_n(front.pixel(x, y), 4, moved.pixel(x + 3, y + 2));
  std::filesystem::remove(layers2 / "body" / "front.joint-front_right.png");
  writePng(layers2 / "body" / "front.png", moved);
  writePng(layers2 / "upper_arm" / "rear.png", *armLayer(View::Front));
  std::filesystem::remove(layers2 / "upper_arm" / "left.png");
  writePng(layers2 / "tail" / "front.png", bodyFrontMask());
  auto art = readArt(layers2);
  ASSERT_TRUE(art.ok()) << art.error().message();
  auto plan = planReimport(document, *art);
  ASSERT_TRUE(plan.ok()) << plan.error().message();
  EXPECT_EQ(plan->partsAdded, 1);
  EXPECT_EQ(plan->viewsUpdated, 3);   // body/front, upper_arm/rear, tail/front
  EXPECT_EQ(plan->viewsKept, 1);      // upper_arm/left
  EXPECT_EQ(plan->pinsMoved, 0);      // the body moved as a whole (see below)
  EXPECT_GT(plan->lambdaUpdated, 0);  // the arm's rear view and the tail tell new depths
  const std::string oldDrawing = document.project().parts[0].view(View::Front).drawing;
  ASSERT_TRUE(applyReimport(document, std::move(*plan)).ok());
  // Automatic λ follows the new drawings in the same step; the λ set by hand stays (below).
  const AutoLambda automatic = automaticLambda(document);
  for (std::size_t p = 0; p < document.project().parts.size(); ++p) {
    for (View v : kAllViews) {
      const PartView& pv = document.project().parts[p].view(v);
      if (pv.absent || pv.lambdaOverride) continue;
      EXPECT_DOUBLE_EQ(pv.lambda, automatic.lambda[p][static_cast<std::size_t>(viewIndex(v))])
          << document.project().parts[p].name << " " << viewName(v);
    }
  }

  const Project& after = document.project();
  ASSERT_EQ(after.parts.size(), 3u);
  const PartView& body = after.parts[0].view(View::Front);
  EXPECT_EQ(body.placement, (Vec2{placementBefore.x + 3, placementBefore.y + 2}));
  // Same pixels, only moved on the canvas: the same file.
  EXPECT_EQ(body.drawing, oldDrawing);
  const PartView& rear = after.parts[1].view(View::Rear);
  EXPECT_NE(rear.drawing.find("rear-"), std::string::npos) << rear.drawing;  // content-addressed
  EXPECT_TRUE(std::filesystem::exists(projectFile.parent_path() / rear.drawing));
  EXPECT_EQ(body.lambda, 0.75);
  EXPECT_TRUE(body.lambdaOverride);
  // The whole body moved on the canvas, so mask and pin moved with it: same drawing pixels.
  EXPECT_TRUE(*document.images(0, View::Front).jointMasks[0] == maskBefore);
  EXPECT_EQ(after.parts[0].pins[0].points[0], (Vec2{4, 6}));
  EXPECT_FALSE(after.parts[1].view(View::Left).absent);  // kept
  EXPECT_FALSE(after.parts[1].view(View::Rear).absent);  // new
  EXPECT_EQ(after.parts[2].name, "tail");

  document.undo();
  EXPECT_EQ(document.project().parts.size(), 2u);
  EXPECT_EQ(document.project().parts[0].view(View::Front).drawing, oldDrawing);
  EXPECT_TRUE(document.project().parts[1].view(View::Rear).absent);
  document.redo();
  EXPECT_EQ(document.project().parts.size(), 3u);
  ASSERT_TRUE(document.save().ok());
  auto reloaded = EditDocument::load(projectFile);
  ASSERT_TRUE(reloaded.ok());
  EXPECT_TRUE(reloaded->problems().empty());
  EXPECT_EQ(projectToJson(reloaded->project()), projectToJson(document.project()));
  EXPECT_TRUE(*reloaded->images(0, View::Front).jointMasks[0] == maskBefore);
}

TEST(Reimport, AMovedTrimMovesMasksAndPinsWithTheDrawing) {
  test::TempDir dir;
  makeLayerFolder(dir / "layers");
  const auto projectFile = dir / "project" / "character.json";
  ASSERT_TRUE(importArt(dir / "layers", projectFile).ok());
  auto loaded = EditDocument::load(projectFile);
  ASSERT_TRUE(loaded.ok());
  EditDocument& document = *loaded;
  ASSERT_TRUE(editProject(document, "pin", [](Project& p) {
    p.parts[0].pins.push_back({{View::Front, View::FrontRight}, {Vec2{5, 7}, Vec2{5, 7}}});
    return true;
  }));
  const Image maskBefore = *document.images(0, View::Front).jointMasks[1];
  // New front: the artist extended the body 4 px to the left and 1 px up: the trim's origin moves
  // by (-4, -1), so drawing-pixel positions of what was there grow by (4, 1).
  Image grown = bodyLayer(View::Front);
  fillRect(grown, 4, 9, 4, 21, {200, 50, 40, 255});
  writePng(dir / "layers" / "body" / "front.png", grown);
  std::filesystem::remove(dir / "layers" / "body" / "front.joint-front_right.png");
  auto art = readArt(dir / "layers");
  ASSERT_TRUE(art.ok());
  auto plan = planReimport(document, *art);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->masksMoved, 1);
  ASSERT_TRUE(applyReimport(document, std::move(*plan)).ok());
  EXPECT_EQ(document.project().parts[0].pins[0].points[0], (Vec2{9, 8}));
  const Image& mask = *document.images(0, View::Front).jointMasks[1];
  ASSERT_EQ(mask.width, maskBefore.width + 4);
  ASSERT_EQ(mask.height, maskBefore.height + 1);
  for (int y = 0; y < maskBefore.height; ++y)
    for (int x = 0; x < maskBefore.width; ++x)
      ASSERT_EQ(mask.pixel(x + 4, y + 1)[3], maskBefore.pixel(x, y)[3]) << x << "," << y;
  EXPECT_TRUE(document.maskUnsaved(0, View::Front, 1));
}

TEST(Reimport, UntitledDocumentIsRefused) {
  EditDocument untitled;
  ArtSet art;
  auto plan = planReimport(untitled, art);
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().message().find("save it first"), std::string::npos);
}

// ---- Frame-by-frame drawings -------------------------------------------------------------------------

// A blink: three frames of the body's front view, the eye shut in the middle one.
Image blinkFrame(int frame) {
  Image image = bodyLayer(View::Front);
  if (frame == 1) fillRect(image, 10, 12, 3, 3, {200, 50, 40, 255});
  return image;
}

TEST(ImportArt, FrameFoldersBecomeDrawingFramesOfTheProject) {
  test::TempDir dir;
  makeLayerFolder(dir / "layers");
  std::filesystem::remove(dir / "layers" / "body" / "front.png");
  // Numbered from 1 with a prefix, as many exporters write them.
  for (int k = 0; k < 3; ++k)
    writePng(dir / "layers" / "body" / "front" / ("blink_00" + std::to_string(k + 1) + ".png"), blinkFrame(k));
  writePng(dir / "layers" / "body" / "front" / "notes.png.txt", Image(1, 1));
  auto art = readArt(dir / "layers");
  ASSERT_TRUE(art.ok()) << art.error().message();
  EXPECT_EQ(art->extraFrames, 2);
  const auto projectFile = dir / "project" / "character.json";
  ASSERT_TRUE(importArt(dir / "layers", projectFile).ok());
  const auto validated = validateProjectFile(projectFile);
  ASSERT_TRUE(validated.ok()) << validated.errors[0].message();
  auto loaded = loadProject(projectFile);
  ASSERT_TRUE(loaded.ok());
  const PartView& front = loaded->project.parts[0].view(View::Front);
  ASSERT_EQ(front.frames.size(), 2u);
  EXPECT_EQ(front.drawingCount(), 3);
  auto shut = loadPng(projectFile.parent_path() / front.frames[0].drawing);
  ASSERT_TRUE(shut.ok());
  EXPECT_TRUE(*shut == crop(blinkFrame(1), 8, 10, 14, 20));
  // A gap in the numbering is an error naming the missing frame.
  std::filesystem::remove(dir / "layers" / "body" / "front" / "blink_002.png");
  auto gap = readArt(dir / "layers");
  ASSERT_FALSE(gap.ok());
  EXPECT_NE(gap.error().message().find("frame 1 is missing"), std::string::npos) << gap.error().message();
}

TEST(Reimport, ChangedFramesGetNewFilesAndUnchangedOnesKeepTheirs) {
  test::TempDir dir;
  makeLayerFolder(dir / "layers");
  std::filesystem::remove(dir / "layers" / "body" / "front.png");
  for (int k = 0; k < 3; ++k) writePng(dir / "layers" / "body" / "front" / (std::to_string(k) + ".png"), blinkFrame(k));
  const auto projectFile = dir / "project" / "character.json";
  ASSERT_TRUE(importArt(dir / "layers", projectFile).ok());
  auto loaded = EditDocument::load(projectFile);
  ASSERT_TRUE(loaded.ok());
  EditDocument& document = *loaded;
  const std::vector<DrawingFrame> before = document.project().parts[0].view(View::Front).frames;
  // Frame 2 redrawn (the eye half open).
  Image halfOpen = blinkFrame(2);
  fillRect(halfOpen, 10, 13, 3, 1, {200, 50, 40, 255});
  writePng(dir / "layers" / "body" / "front" / "2.png", halfOpen);
  auto art = readArt(dir / "layers");
  ASSERT_TRUE(art.ok());
  auto plan = planReimport(document, *art);
  ASSERT_TRUE(plan.ok()) << plan.error().message();
  EXPECT_EQ(plan->framesUpdated, 1);
  EXPECT_EQ(plan->viewsUpdated, 0);
  ASSERT_TRUE(applyReimport(document, std::move(*plan)).ok());
  const auto& after = document.project().parts[0].view(View::Front).frames;
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0], before[0]);
  EXPECT_NE(after[1].drawing, before[1].drawing);
  auto redrawn = loadPng(projectFile.parent_path() / after[1].drawing);
  ASSERT_TRUE(redrawn.ok());
  EXPECT_TRUE(*redrawn == crop(halfOpen, 8, 10, 14, 20));
  document.undo();
  EXPECT_EQ(document.project().parts[0].view(View::Front).frames, before);
  EXPECT_TRUE(std::filesystem::exists(projectFile.parent_path() / before[1].drawing));
}

// A one-sheet atlas of the body: in each view a row of frames, frame c named
// "body/<view>/<names(v)[c]>" and drawn by cell(v, c).
void writeBodyAtlas(const std::filesystem::path& atlas, const std::function<std::vector<std::string>(View)>& names,
                    const std::function<Image(View, std::size_t)>& cell) {
  Image sheet(kW * 5, kH * 8);
  nlohmann::json frames = nlohmann::json::array();
  for (View v : kAllViews) {
    const int row = viewIndex(v);
    const std::vector<std::string> named = names(v);
    for (std::size_t c = 0; c < named.size(); ++c) {
      const Image drawn = cell(v, c);
      for (int y = 0; y < kH; ++y)
        std::copy_n(drawn.pixel(0, y), kW * 4, sheet.pixel(static_cast<int>(c) * kW, row * kH + y));
      frames.push_back({{"filename", "body/" + std::string(viewName(v)) + "/" + named[c]},
                        {"frame", {{"x", static_cast<int>(c) * kW}, {"y", row * kH}, {"w", kW}, {"h", kH}}}});
    }
  }
  writePng(atlas.parent_path() / "sheet.png", sheet);
  test::writeText(atlas, nlohmann::json({{"frames", frames}, {"meta", {{"image", "sheet.png"}}}}).dump());
}

TEST(ImportArt, ClipNamesBecomeClipsThatStepThroughTheirFrames) {
  // An atlas of "body/<view>/<clip>/<frame>": an idle of 2 frames and a blink of 3 in the front
  // view, one frame of each elsewhere.
  test::TempDir dir;
  const auto names = [](View v) {
    return v == View::Front ? std::vector<std::string>{"idle/0", "idle/1", "blink/0", "blink/1", "blink/2"}
                            : std::vector<std::string>{"idle/0"};
  };
  writeBodyAtlas(dir / "atlas.json", names, [](View v, std::size_t c) {
    return v == View::Front && c >= 2 ? blinkFrame(static_cast<int>(c) - 2) : bodyLayer(v);
  });
  auto art = readArt(dir / "atlas.json");
  ASSERT_TRUE(art.ok()) << art.error().message();
  EXPECT_EQ(art->patternUsed, "{part}/{view}/{clip}/{frame}");
  ASSERT_EQ(art->clips.size(), 2u);
  const auto projectFile = dir / "project" / "body.json";
  ImportOptions options;
  options.clipFrameRate = 10;
  ASSERT_TRUE(importArt(dir / "atlas.json", projectFile, options).ok());
  auto loaded = loadProject(projectFile);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  const Project& project = loaded->project;
  // Drawing order in the front view: the clips by name, blink (3) then idle (2).
  EXPECT_EQ(project.parts[0].view(View::Front).drawingCount(), 5);
  const Clip* blink = project.findClip("blink");
  const Clip* idle = project.findClip("idle");
  ASSERT_NE(blink, nullptr);
  ASSERT_NE(idle, nullptr);
  EXPECT_DOUBLE_EQ(blink->duration, 0.3);
  EXPECT_DOUBLE_EQ(idle->duration, 0.2);
  const auto& blinkKeys = blink->findPart("body")->view(View::Front).keys(Channel::Drawing);
  ASSERT_EQ(blinkKeys.size(), 3u);
  EXPECT_EQ(blinkKeys[2].value, 2);
  EXPECT_DOUBLE_EQ(blinkKeys[2].time, 0.2);
  const auto& idleKeys = idle->findPart("body")->view(View::Front).keys(Channel::Drawing);
  ASSERT_EQ(idleKeys.size(), 2u);
  EXPECT_EQ(idleKeys[0].value, 3);  // after blink's three
  // The shut-eye drawing is the one the blink shows at 0.1 s.
  EXPECT_EQ(sampleChannel(blinkKeys, 0.1, 0), 1);
  auto shut = loadPng(projectFile.parent_path() / project.parts[0].view(View::Front).frames[0].drawing);
  ASSERT_TRUE(shut.ok());
  EXPECT_TRUE(*shut == crop(blinkFrame(1), 8, 10, 14, 20));
  EXPECT_TRUE(validateProjectFile(projectFile).ok());
}

TEST(ImportArt, FramesWithoutAClipNameBecomeALoopNamedAfterTheSource) {
  // "body/<view>/<frame>": a 3-frame cycle in the front view and 2 frames at the right, no clip
  // names (as a sprite tool exports a run cycle).
  test::TempDir dir;
  writeBodyAtlas(
      dir / "run cycle.json",
      [](View v) {
        return v == View::Front   ? std::vector<std::string>{"0", "1", "2"}
               : v == View::Right ? std::vector<std::string>{"0", "1"}
                                  : std::vector<std::string>{"0"};
      },
      [](View v, std::size_t c) { return c == 0 ? bodyLayer(v) : blinkFrame(static_cast<int>(c % 3)); });
  const auto projectFile = dir / "project" / "body.json";
  ImportOptions options;
  options.clipFrameRate = 8;
  ASSERT_TRUE(importArt(dir / "run cycle.json", projectFile, options).ok());
  auto loaded = loadProject(projectFile);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  const Project& project = loaded->project;
  ASSERT_EQ(project.clips.size(), 1u);
  const Clip* cycle = project.findClip("run_cycle");  // the source's name, in clip-name characters
  ASSERT_NE(cycle, nullptr);
  EXPECT_EQ(cycle->mode, ClipMode::Loop);
  EXPECT_DOUBLE_EQ(cycle->duration, 3.0 / 8);
  EXPECT_DOUBLE_EQ(cycle->frameRate, 8);
  const auto& front = cycle->findPart("body")->view(View::Front).keys(Channel::Drawing);
  ASSERT_EQ(front.size(), 3u);
  EXPECT_EQ(sampleChannel(front, 0.0, -1), 0);
  EXPECT_EQ(sampleChannel(front, 0.2, -1), 1);
  EXPECT_EQ(sampleChannel(front, 0.3, -1), 2);
  const auto& right = cycle->findPart("body")->view(View::Right).keys(Channel::Drawing);
  EXPECT_EQ(right.size(), 2u);
  EXPECT_EQ(cycle->findPart("body")->view(View::Rear).keys(Channel::Drawing).size(), 0u);  // one drawing: no track
  EXPECT_TRUE(validateProjectFile(projectFile).ok());
}

TEST(ImportArt, AsepriteFrameDurationsTimeTheClip) {
  // Aseprite's frames carry "duration" (ms): a walk of 100, 100, 200 ms keeps that timing, a nod
  // of equal 80 ms frames gets a 12.5 frames/s grid; a bad duration names its frame.
  test::TempDir dir;
  Image sheet(kW * 5, kH * 8);
  auto atlas = [&](const std::vector<std::pair<std::string, double>>& frontFrames) {
    nlohmann::json frames = nlohmann::json::array();
    for (View v : kAllViews) {
      const int row = viewIndex(v);
      for (std::size_t c = 0; c < frontFrames.size(); ++c) {
        if (v != View::Front && c > 0) break;
        const Image cell = bodyLayer(v);
        for (int y = 0; y < kH; ++y)
          std::copy_n(cell.pixel(0, y), kW * 4, sheet.pixel(static_cast<int>(c) * kW, row * kH + y));
        const std::string& clip = frontFrames[c].first;
        int index = 0;
        for (std::size_t before = 0; before < c; ++before) index += frontFrames[before].first == clip;
        nlohmann::json frame = {
            {"filename", "body/" + std::string(viewName(v)) + "/" + clip + "/" + std::to_string(index)},
            {"frame", {{"x", static_cast<int>(c) * kW}, {"y", row * kH}, {"w", kW}, {"h", kH}}}};
        if (frontFrames[c].second != 0) frame["duration"] = frontFrames[c].second;
        frames.push_back(frame);
      }
    }
    writePng(dir / "sheet.png", sheet);
    test::writeText(dir / "atlas.json",
                    nlohmann::json({{"frames", frames}, {"meta", {{"image", "sheet.png"}}}}).dump());
  };
  atlas({{"walk", 100}, {"walk", 100}, {"walk", 200}, {"nod", 80}, {"nod", 80}});
  const auto projectFile = dir / "project" / "body.json";
  auto imported = importArt(dir / "atlas.json", projectFile);
  ASSERT_TRUE(imported.ok()) << imported.error().message();
  auto loaded = loadProject(projectFile);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  const Clip* walk = loaded->project.findClip("walk");
  const Clip* nod = loaded->project.findClip("nod");
  ASSERT_NE(walk, nullptr);
  ASSERT_NE(nod, nullptr);
  EXPECT_DOUBLE_EQ(walk->duration, 0.4);
  EXPECT_EQ(walk->frameRate, 0) << "uneven frames: no grid";
  const auto& walkKeys = walk->findPart("body")->view(View::Front).keys(Channel::Drawing);
  ASSERT_EQ(walkKeys.size(), 3u);
  EXPECT_DOUBLE_EQ(walkKeys[1].time, 0.1);
  EXPECT_DOUBLE_EQ(walkKeys[2].time, 0.2);
  EXPECT_DOUBLE_EQ(nod->duration, 0.16);
  EXPECT_DOUBLE_EQ(nod->frameRate, 12.5);
  // (The other views hold walk's frame 0 only, with the same 100 ms: the durations agree.)
  EXPECT_TRUE(std::none_of(imported->warnings.begin(), imported->warnings.end(),
                           [](const Warning& w) { return w.what.find("lasts") != std::string::npos; }));
  atlas({{"walk", 100}, {"walk", -5}});
  auto bad = readArt(dir / "atlas.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().where.find("/duration"), std::string::npos) << bad.error().message();
  EXPECT_NE(bad.error().what.find("body/front/walk/1"), std::string::npos) << bad.error().message();
}

}  // namespace
}  // namespace standee::authoring
