#include "standee/authoring/build/auto_lambda.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "standee/authoring/mesh/mesh_build.h"
#include "test_support.h"

namespace standee::authoring {
namespace {

struct Mannequin {
  Project project;
  PartViewDrawings drawings;
  nlohmann::json truth;  ///< truth/depths.json: metres toward each view's viewer.
};

const Mannequin& mannequin() {
  static const Mannequin m = [] {
    Mannequin out;
    auto loaded = loadProject(test::mannequinProject());
    EXPECT_TRUE(loaded.ok());
    out.project = loaded->project;
    std::vector<Error> errors;
    out.drawings = loadDrawings(out.project, test::mannequinProject(), errors);
    EXPECT_TRUE(errors.empty());
    out.truth = nlohmann::json::parse(test::readText(test::mannequinProject().parent_path() / "truth" / "depths.json"));
    return out;
  }();
  return m;
}

// The product's acceptance check: in every view, whenever two parts' true depths differ by more
// than a centimetre, the automatic λ orders them the same way.
TEST(AutoLambda, OrderMatchesTheMannequinsTrueDepthInEveryView) {
  const Mannequin& m = mannequin();
  const AutoLambda automatic = computeAutoLambda(m.project, m.drawings);
  ASSERT_EQ(automatic.lambda.size(), m.project.parts.size());
  int compared = 0;
  for (View view : kAllViews) {
    const auto v = static_cast<std::size_t>(viewIndex(view));
    for (std::size_t a = 0; a < m.project.parts.size(); ++a) {
      for (std::size_t b = a + 1; b < m.project.parts.size(); ++b) {
        const std::string view_name(viewName(view));
        const double ta = m.truth["parts"][m.project.parts[a].name][view_name].get<double>();
        const double tb = m.truth["parts"][m.project.parts[b].name][view_name].get<double>();
        if (std::abs(ta - tb) <= 0.01) continue;
        ++compared;
        EXPECT_EQ(ta > tb, automatic.lambda[a][v] > automatic.lambda[b][v])
            << view_name << ": " << m.project.parts[a].name << " (true " << ta << " m, λ " << automatic.lambda[a][v]
            << ") vs " << m.project.parts[b].name << " (true " << tb << " m, λ " << automatic.lambda[b][v] << ")";
      }
    }
  }
  EXPECT_GT(compared, 500);
}

// Measured λ is depth in units of depthUnitPx: close to the truth the mannequin was built from.
TEST(AutoLambda, MeasuredValuesAreCloseToTheTrueDepths) {
  const Mannequin& m = mannequin();
  const AutoLambda automatic = computeAutoLambda(m.project, m.drawings);
  const double metresPerLambda = m.project.depthUnitPx / m.project.pixelsPerUnit;
  double worst = 0;
  for (std::size_t p = 0; p < m.project.parts.size(); ++p) {
    for (View view : kAllViews) {
      const double truth = m.truth["parts"][m.project.parts[p].name][std::string(viewName(view))].get<double>();
      worst = std::max(
          worst, std::abs(automatic.lambda[p][static_cast<std::size_t>(viewIndex(view))] - truth / metresPerLambda));
    }
  }
  // Centroids of drawn silhouettes are not the parts' 3D reference points; half a λ unit (2.5 cm).
  EXPECT_LT(worst, 0.5);
}

TEST(AutoLambda, RearAndLeftAreTheNegatedFrontAndRight) {
  const Mannequin& m = mannequin();
  const AutoLambda automatic = computeAutoLambda(m.project, m.drawings);
  for (const auto& lambda : automatic.lambda) {
    EXPECT_DOUBLE_EQ(lambda[viewIndex(View::Rear)], -lambda[viewIndex(View::Front)]);
    EXPECT_DOUBLE_EQ(lambda[viewIndex(View::Left)], -lambda[viewIndex(View::Right)]);
  }
}

TEST(AutoLambda, ZeroPartMovesTheOriginAndRankedGivesIntegers) {
  const Mannequin& m = mannequin();
  AutoLambdaParams params;
  params.zeroPart = "head";
  params.ranked = true;
  const AutoLambda automatic = computeAutoLambda(m.project, m.drawings, params);
  EXPECT_TRUE(automatic.warnings.empty());
  const std::size_t head = 0;
  ASSERT_EQ(m.project.parts[head].name, "head");
  for (View view : kAllViews) EXPECT_EQ(automatic.lambda[head][static_cast<std::size_t>(viewIndex(view))], 0.0);
  for (const auto& lambda : automatic.lambda)
    for (double value : lambda) EXPECT_EQ(value, std::round(value));
  // The eyes are in front of the head, the hair behind it.
  const auto front = static_cast<std::size_t>(viewIndex(View::Front));
  EXPECT_GT(automatic.lambda[2][front], 0.0);
  EXPECT_LT(automatic.lambda[1][front], 0.0);
}

TEST(AutoLambda, UnknownDepthsAndZeroPartAreReported) {
  Project project;
  project.name = "lonely";
  project.canvasWidth = project.canvasHeight = 8;
  Part part;
  part.name = "blob";
  for (View view : kAllViews) part.view(view).absent = view != View::Front;
  part.view(View::Front).drawing = "blob.png";
  project.parts.push_back(part);
  PartViewDrawings drawings(1);
  Image image(2, 2);
  for (auto& byte : image.rgba) byte = 255;
  drawings(0, View::Front) = image;
  AutoLambdaParams params;
  params.zeroPart = "nobody";
  const AutoLambda automatic = computeAutoLambda(project, drawings, params);
  ASSERT_EQ(automatic.warnings.size(), 2U);
  EXPECT_NE(automatic.warnings[0].what.find("neither the left nor the right"), std::string::npos);
  EXPECT_NE(automatic.warnings[1].what.find("not a part"), std::string::npos);
}

TEST(AutoLambda, ApplyKeepsOverridesAndOrdersByLambda) {
  Project project = mannequin().project;
  const std::size_t eye = 2;
  project.parts[eye].view(View::Front).lambda = -7.0;
  project.parts[eye].view(View::Front).lambdaOverride = true;
  project.parts[0].view(View::Front).drawOrder = 99;
  project.parts[0].view(View::Front).drawOrderOverride = true;
  const AutoLambda automatic = computeAutoLambda(project, mannequin().drawings);
  EXPECT_GT(applyAutoLambda(project, automatic), 0);
  EXPECT_EQ(project.parts[eye].view(View::Front).lambda, -7.0);
  EXPECT_EQ(project.parts[0].view(View::Front).drawOrder, 99);
  for (View view : kAllViews) {
    for (const Part& a : project.parts) {
      for (const Part& b : project.parts) {
        const PartView& pa = a.view(view);
        const PartView& pb = b.view(view);
        if (pa.absent || pb.absent || pa.drawOrderOverride || pb.drawOrderOverride) continue;
        if (pa.lambda < pb.lambda) {
          EXPECT_LT(pa.drawOrder, pb.drawOrder) << a.name << " " << b.name;
        }
      }
    }
  }
  // Applying again changes nothing.
  EXPECT_EQ(applyAutoLambda(project, automatic), 0);
}

}  // namespace
}  // namespace standee::authoring
