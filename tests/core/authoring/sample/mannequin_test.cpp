// The mannequin is the ground truth for every quality measure, so its data is tested hard:
// determinism (the committed sample regenerates byte for byte), left/right, layer order against
// the true 3D render, joint masks on the right side.
#include "standee/authoring/sample/mannequin.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "standee/authoring/document/project_files.h"
#include "standee/runtime/project_json.h"
#include "test_support.h"

namespace standee::authoring {
namespace {

const std::filesystem::path kSample = test::sourceDir() / "projects" / "mannequin";

const Project& sampleProject() {
  static const Project project = [] {
    auto loaded = loadProject(kSample / "mannequin.json");
    EXPECT_TRUE(loaded.ok()) << (loaded.ok() ? "" : loaded.error().message());
    return loaded.ok() ? loaded->project : Project{};
  }();
  return project;
}

// The files of a sample, without its build folder (derived data, not committed).
std::vector<std::filesystem::path> filesUnder(const std::filesystem::path& root) {
  std::vector<std::filesystem::path> files;
  for (auto it = std::filesystem::recursive_directory_iterator(root);
       it != std::filesystem::recursive_directory_iterator(); ++it) {
    if (it->is_directory() && it->path().extension() == ".build") {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) files.push_back(std::filesystem::relative(it->path(), root));
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Mannequin, RegeneratesTheCommittedSampleByteForByte) {
  test::TempDir dir;
  ASSERT_TRUE(writeMannequinProject(dir.path()).ok());
  const auto expected = filesUnder(kSample);
  const auto written = filesUnder(dir.path());
  ASSERT_EQ(written, expected);
  ASSERT_GT(written.size(), 400u);
  for (const auto& file : written) {
    EXPECT_TRUE(test::readText(dir.path() / file) == test::readText(kSample / file)) << file << " differs";
  }
}

TEST(Mannequin, SampleValidatesAndHasEnoughParts) {
  const auto diagnostics = validateProjectFile(kSample / "mannequin.json");
  EXPECT_TRUE(diagnostics.ok()) << (diagnostics.ok() ? "" : diagnostics.errors[0].message());
  EXPECT_TRUE(diagnostics.warnings.empty());
  EXPECT_GE(sampleProject().parts.size(), 14u);
}

double centreX(const Project& project, std::string_view partName, View view) {
  const Part* part = project.findPart(partName);
  EXPECT_NE(part, nullptr) << partName;
  if (!part || part->view(view).absent) return NAN;
  auto image = loadPng(kSample / part->view(view).drawing);
  EXPECT_TRUE(image.ok());
  return part->view(view).placement.x + image->width / 2.0;
}

TEST(Mannequin, LeftAndRightAreNotSwapped) {
  const Project& p = sampleProject();
  // Facing us, the character's right hand is on our left.
  EXPECT_LT(centreX(p, "hand_r", View::Front), centreX(p, "hand_l", View::Front));
  EXPECT_LT(centreX(p, "eye_r", View::Front), centreX(p, "eye_l", View::Front));
  // From behind it is the other way round.
  EXPECT_GT(centreX(p, "hand_r", View::Rear), centreX(p, "hand_l", View::Rear));
  // In the right view we see its right side and it faces our right: the mouth is right of the
  // head's centre; in the left view, left of it.
  EXPECT_GT(centreX(p, "mouth", View::Right), centreX(p, "head", View::Right));
  EXPECT_LT(centreX(p, "mouth", View::Left), centreX(p, "head", View::Left));
  // Hidden parts are absent: the left eye in the right view, the mouth from behind.
  EXPECT_TRUE(p.findPart("eye_l")->view(View::Right).absent);
  EXPECT_TRUE(p.findPart("mouth")->view(View::Rear).absent);
  EXPECT_FALSE(p.findPart("eye_r")->view(View::Right).absent);
}

// Composites the sample's layers in draw order (straight-alpha "over"), as the runtime will;
// `reversed` stacks them the wrong way round, to show the comparison below can fail.
Image composite(const Project& project, View view, bool reversed = false) {
  Image out(project.canvasWidth, project.canvasHeight);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < project.parts.size(); ++i) {
    if (!project.parts[i].view(view).absent) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return project.parts[a].view(view).drawOrder < project.parts[b].view(view).drawOrder;
  });
  if (reversed) std::reverse(order.begin(), order.end());
  std::vector<double> acc(out.rgba.size(), 0.0);  // premultiplied
  for (std::size_t index : order) {
    const PartView& pv = project.parts[index].view(view);
    auto image = loadPng(kSample / pv.drawing);
    EXPECT_TRUE(image.ok());
    for (int y = 0; y < image->height; ++y) {
      for (int x = 0; x < image->width; ++x) {
        const std::uint8_t* s = image->pixel(x, y);
        const double a = s[3] / 255.0;
        const std::size_t at = (static_cast<std::size_t>(y + static_cast<int>(pv.placement.y)) * project.canvasWidth +
                                static_cast<std::size_t>(x + static_cast<int>(pv.placement.x))) *
                               4;
        for (int c = 0; c < 3; ++c) acc[at + c] = s[c] * a + acc[at + c] * (1 - a);
        acc[at + 3] = a + acc[at + 3] * (1 - a);
      }
    }
  }
  for (std::size_t i = 0; i < out.rgba.size(); i += 4) {
    const double a = acc[i + 3];
    for (int c = 0; c < 3; ++c) out.rgba[i + c] = static_cast<std::uint8_t>(a > 0 ? std::lround(acc[i + c] / a) : 0);
    out.rgba[i + 3] = static_cast<std::uint8_t>(std::lround(a * 255));
  }
  return out;
}

struct CompositeMatch {
  double silhouetteIou = 0;
  double colourMismatch = 0;  // share of pixels opaque in both whose colours differ clearly
};

CompositeMatch compareWithTruth(const Image& drawn, View view) {
  char name[64];
  std::snprintf(name, sizeof name, "azimuth_%04d.png", viewIndex(view) * 450);
  auto truth = loadPng(kSample / "truth" / name);
  EXPECT_TRUE(truth.ok()) << name;
  if (!truth.ok()) return {};
  long long both = 0, either = 0, mismatch = 0, opaque = 0;
  for (std::size_t i = 0; i < drawn.rgba.size(); i += 4) {
    const bool a = drawn.rgba[i + 3] > 127, b = truth->rgba[i + 3] > 127;
    both += a && b;
    either += a || b;
    if (a && b && drawn.rgba[i + 3] == 255 && truth->rgba[i + 3] == 255) {
      ++opaque;
      int diff = 0;
      for (std::size_t c = 0; c < 3; ++c) diff += std::abs(drawn.rgba[i + c] - truth->rgba[i + c]);
      mismatch += diff > 48;
    }
  }
  return {static_cast<double>(both) / static_cast<double>(either),
          static_cast<double>(mismatch) / static_cast<double>(opaque)};
}

TEST(Mannequin, LayersInDrawOrderReproduceTheTrue3dRender) {
  const Project& project = sampleProject();
  for (View view : kAllViews) {
    const CompositeMatch match = compareWithTruth(composite(project, view), view);
    const CompositeMatch wrongOrder = compareWithTruth(composite(project, view, true), view);
    std::printf("measured %-11s silhouette IoU %.4f, colour mismatch %.2f %% (reversed order %.2f %%)\n",
                std::string(viewName(view)).c_str(), match.silhouetteIou, 100 * match.colourMismatch,
                100 * wrongOrder.colourMismatch);
    // Flat layers cannot show where solids interpenetrate (shoulders in the torso, hips in the
    // pelvis, knees, hair over the skull): there one layer wins over the whole overlap. Measured
    // 3-7 % of the opaque pixels; a wrong layer order is far worse.
    EXPECT_GT(match.silhouetteIou, 0.995) << viewName(view);
    EXPECT_LT(match.colourMismatch, 0.08) << viewName(view);
    EXPECT_GT(wrongOrder.colourMismatch, 2 * match.colourMismatch) << viewName(view);
  }
}

TEST(Mannequin, JointMasksLieInsideTheirDrawingsOnTheSideSeenByTheNeighbour) {
  const Project& project = sampleProject();
  int masks = 0;
  for (const Part& part : project.parts) {
    for (View view : kAllViews) {
      const PartView& pv = part.view(view);
      if (pv.absent) continue;
      auto drawing = loadPng(kSample / pv.drawing);
      ASSERT_TRUE(drawing.ok());
      for (int slot = 0; slot < 2; ++slot) {
        ASSERT_FALSE(pv.jointMasks[static_cast<std::size_t>(slot)].empty());
        auto mask = loadPng(kSample / pv.jointMasks[static_cast<std::size_t>(slot)]);
        ASSERT_TRUE(mask.ok());
        ASSERT_EQ(mask->width, drawing->width);
        for (int y = 0; y < mask->height; ++y) {
          for (int x = 0; x < mask->width; ++x) {
            if (mask->alpha(x, y) >= kMaskAlphaThreshold) {
              ASSERT_GT(drawing->alpha(x, y), 0) << part.name << " " << viewName(view);
            }
          }
        }
        ++masks;
      }
    }
  }
  EXPECT_GT(masks, 200);
  // Front head, mask toward front_right (the viewer moves toward the character's right, -x, our
  // left): the disappearing margin is the far side, on our right.
  const PartView& head = project.findPart("head")->view(View::Front);
  auto mask = loadPng(kSample / head.jointMasks[1]);
  auto drawing = loadPng(kSample / head.drawing);
  ASSERT_TRUE(mask.ok() && drawing.ok());
  double jointX = 0, marginX = 0;
  long long joint = 0, margin = 0;
  for (int y = 0; y < mask->height; ++y) {
    for (int x = 0; x < mask->width; ++x) {
      if (drawing->alpha(x, y) < 128) continue;
      if (mask->alpha(x, y) >= kMaskAlphaThreshold) {
        jointX += x;
        ++joint;
      } else {
        marginX += x;
        ++margin;
      }
    }
  }
  ASSERT_GT(joint, 0);
  ASSERT_GT(margin, 0);
  EXPECT_GT(marginX / margin, jointX / joint);
}

TEST(Mannequin, TrueDepthsAreWrittenAndDrawOrderFollowsThemForSeparatedParts) {
  const auto depths = nlohmann::json::parse(test::readText(kSample / "truth" / "depths.json"));
  const Mannequin mannequin = buildMannequin();
  for (std::size_t i = 0; i < mannequin.parts.size(); ++i) {
    for (View view : kAllViews) {
      EXPECT_NEAR(depths["parts"][mannequin.parts[i].name][std::string(viewName(view))].get<double>(),
                  mannequinPartDepth(mannequin, i, view), 1e-4);
    }
  }
  // In the right view the right arm (which overlaps the torso) is drawn over it; the right hand
  // is nearer the viewer than the torso, the left hand farther.
  const Project& p = sampleProject();
  EXPECT_GT(p.findPart("upper_arm_r")->view(View::Right).drawOrder, p.findPart("torso")->view(View::Right).drawOrder);
  EXPECT_LT(p.findPart("lower_arm_l")->view(View::Right).drawOrder, p.findPart("torso")->view(View::Right).drawOrder);
  EXPECT_GT(depths["parts"]["hand_r"]["right"].get<double>(), depths["parts"]["torso"]["right"].get<double>());
  EXPECT_LT(depths["parts"]["hand_l"]["right"].get<double>(), depths["parts"]["torso"]["right"].get<double>());
}

TEST(Mannequin, TruthRenderAtAnyAzimuthIsDeterministicAndTurns) {
  const Mannequin mannequin = buildMannequin();
  MannequinParams params;
  params.canvasWidth = 120;
  params.canvasHeight = 180;
  params.pixelsPerUnit = 90;
  params.supersample = 1;
  const Image a = renderMannequinTruth(mannequin, 30, 10, params);
  EXPECT_EQ(a, renderMannequinTruth(mannequin, 30, 10, params));
  EXPECT_NE(a, renderMannequinTruth(mannequin, 60, 10, params));
  EXPECT_FALSE(opaqueBounds(a).empty());
}

}  // namespace
}  // namespace standee::authoring
