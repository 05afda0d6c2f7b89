// View transitions (issue 5): correspondence, certified morph, glued margins, exact endpoints,
// direction, fades and fallbacks, build data files, and the cached project build.
#include "standee/authoring/build/transition_build.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

#include <Eigen/Dense>

#include "allocation_counter.h"
#include "shapes.h"
#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/authoring/fit/frame_certificate.h"
#include "standee/authoring/mesh/mesh_build.h"
#include "standee/authoring/reports/software_raster.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/project_json.h"
#include "test_support.h"

namespace standee::authoring {
namespace {

using test::mask;
using test::paint;

struct Drawing {
  Image image;
  Image jointMask;
  MeshResult mesh;
  Vec2 placement;
};

// A drawing with a joint mask toward one side (slot), meshed.
Drawing makeDrawing(Image image, std::optional<Image> joint, int slot, Vec2 placement) {
  Drawing d;
  d.image = std::move(image);
  d.placement = placement;
  std::array<const Image*, 2> masks{nullptr, nullptr};
  if (joint) {
    d.jointMask = std::move(*joint);
    masks[static_cast<std::size_t>(slot)] = &d.jointMask;
  }
  auto meshed = meshDrawing(d.image, masks, AlphaMeshParams{}, "test");
  EXPECT_TRUE(meshed.ok()) << (meshed.ok() ? "" : meshed.error().message());
  if (meshed) d.mesh = std::move(*meshed);
  return d;
}

TransitionSide side(const Drawing& d, int slot, const std::string& label) {
  return TransitionSide{&d.mesh.mesh, slot, d.placement, d.image.width, d.image.height, label};
}

// An ellipse drawing (w x h canvas) with radii rx, ry, and its joint where x > cut (or < cut).
Image ellipse(int w, int h, double rx, double ry) {
  return paint(w, h, [=](double x, double y) {
    const double dx = (x - w / 2.0) / rx, dy = (y - h / 2.0) / ry;
    return dx * dx + dy * dy <= 1.0;
  });
}

// Pixels of `a` and `b` that differ (any channel by more than `tolerance`).
int differingPixels(const Image& a, const Image& b, int tolerance = 0) {
  int count = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
    for (int k = 0; k < 4; ++k) {
      if (std::abs(int(a.rgba[i + k]) - int(b.rgba[i + k])) > tolerance) {
        ++count;
        break;
      }
    }
  }
  return count;
}

Image render(const TransitionFrame& frame, const Image* source, const Image* target, int w, int h) {
  RasterCanvas canvas(w, h);
  rasterizeFrame(frame, source, target, canvas);
  return canvas.toImage();
}

// Compares a render with the drawing drawn whole at its placement: every covered pixel must be
// the drawing's own; returns how many opaque drawing pixels the render misses.
int compareWithDrawing(const Image& rendered, const Image& drawing, Vec2 placement, int& wrongPixels) {
  RasterCanvas canvas(rendered.width, rendered.height);
  rasterizeDrawing(drawing, placement, canvas);
  const Image expected = canvas.toImage();
  int missed = 0;
  wrongPixels = 0;
  for (std::size_t i = 0; i < rendered.rgba.size(); i += 4) {
    if (rendered.rgba[i + 3] == 0) {
      if (expected.rgba[i + 3] == 255) ++missed;
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      if (rendered.rgba[i + k] != expected.rgba[i + k]) {
        ++wrongPixels;
        break;
      }
    }
  }
  return missed;
}

class EllipsePair : public ::testing::Test {
 protected:
  void SetUp() override {
    // Source: a round body whose right part carries over; target: narrower, drawn further right,
    // whose left part carries over (as a part turning away from the viewer).
    source_ =
        makeDrawing(ellipse(120, 140, 50, 62), mask(120, 140, [](double x, double) { return x > 40; }), 1, {40, 30});
    target_ =
        makeDrawing(ellipse(100, 140, 38, 62), mask(100, 140, [](double x, double) { return x < 70; }), 0, {70, 30});
    build_ = buildTransition(side(source_, 1, "blob/front"), side(target_, 0, "blob/front_right"), {}, {});
  }
  Drawing source_, target_;
  TransitionBuild build_;
};

TEST_F(EllipsePair, MorphsCertifiedWithoutFoldsOrSeamGaps) {
  const TransitionReport& r = build_.report;
  ASSERT_EQ(r.kind, TransitionKind::Morph) << r.reason;
  EXPECT_TRUE(r.certified);
  EXPECT_EQ(r.flippedTriangles, 0);
  EXPECT_LT(r.seamGapPx, 1e-6);
  EXPECT_GT(r.morphVertices, 20);
  EXPECT_GT(build_.data.sourceMargin.vertexCount(), 0);
  EXPECT_GT(build_.data.targetMargin.vertexCount(), 0);
  EXPECT_LT(r.envelope.maxK, 1.0);
  EXPECT_GT(r.sampled.minSigma2, 0.0);
  EXPECT_TRUE(validateTransition(build_.data, "test").ok());
}

TEST_F(EllipsePair, EndpointsReproduceTheDrawingsExactly) {
  ASSERT_EQ(build_.report.kind, TransitionKind::Morph) << build_.report.reason;
  TransitionEvaluator evaluator(build_.data);
  TransitionFrame frame = evaluator.makeFrame();
  for (double t : {0.0, 1.0}) {
    evaluator.evaluate(t, frame);
    const Image rendered = render(frame, &source_.image, &target_.image, 260, 200);
    const Drawing& d = t == 0 ? source_ : target_;
    int wrong = 0;
    const int missed = compareWithDrawing(rendered, d.image, d.placement, wrong);
    EXPECT_EQ(wrong, 0) << "t = " << t;
    // Only anti-aliased rim pixels outside the alpha-128 outline may be missing, never an opaque one.
    EXPECT_EQ(missed, 0) << "t = " << t;
  }
}

TEST_F(EllipsePair, MarginsStayGluedToTheMorphAtEveryT) {
  ASSERT_EQ(build_.report.kind, TransitionKind::Morph);
  TransitionEvaluator evaluator(build_.data);
  TransitionFrame frame = evaluator.makeFrame();
  for (double t = 0; t <= 1.0001; t += 0.125) {
    evaluator.evaluate(t, frame);
    for (int layer = 0; layer < 2; ++layer) {
      const MarginLayer& m = layer == 0 ? build_.data.sourceMargin : build_.data.targetMargin;
      const Eigen::MatrixX2d& p = evaluator.marginPositions(layer);
      for (int v = 0; v < m.vertexCount(); ++v) {
        if (m.glue[v] < 0) continue;
        EXPECT_EQ(p.row(v), evaluator.morphPositions().row(m.glue[v])) << "t = " << t;
      }
    }
  }
}

TEST_F(EllipsePair, SameTGivesTheSamePictureInEitherDirectionWithoutAllocating) {
  ASSERT_EQ(build_.report.kind, TransitionKind::Morph);
  TransitionEvaluator evaluator(build_.data);
  TransitionFrame frame = evaluator.makeFrame();
  evaluator.evaluate(0.3, frame);
  const std::vector<TransitionVertex> first = frame.vertices;
  const long long before = cli::allocationCount();
  for (double t : {0.9, 0.7, 0.5, 0.31, 0.3}) evaluator.evaluate(t, frame);  // walking back
  EXPECT_EQ(cli::allocationCount() - before, 0);
  ASSERT_EQ(frame.vertices.size(), first.size());
  EXPECT_EQ(std::memcmp(frame.vertices.data(), first.data(), first.size() * sizeof(TransitionVertex)), 0);
}

TEST_F(EllipsePair, CutsMarginsProgressively) {
  ASSERT_EQ(build_.report.kind, TransitionKind::Morph);
  TransitionEvaluator evaluator(build_.data);
  TransitionFrame frame = evaluator.makeFrame();
  evaluator.evaluate(0.25, frame);
  ASSERT_EQ(frame.layers.size(), 3u);
  EXPECT_EQ(frame.layers[0].kind, LayerKind::SourceMargin);
  EXPECT_FLOAT_EQ(frame.layers[0].cutThreshold, 0.75f);
  EXPECT_EQ(frame.layers[1].kind, LayerKind::TargetMargin);
  EXPECT_FLOAT_EQ(frame.layers[1].cutThreshold, 0.25f);
  EXPECT_FLOAT_EQ(frame.layers[2].blend, 0.25f);
  // Covered area shrinks on the source side and grows on the target side, monotonically.
  auto coverage = [&](double t) {
    evaluator.evaluate(t, frame);
    const Image rendered = render(frame, &source_.image, &target_.image, 260, 200);
    int opaque = 0;
    for (std::size_t i = 3; i < rendered.rgba.size(); i += 4) opaque += rendered.rgba[i] > 0;
    return opaque;
  };
  const int a = coverage(0.0), b = coverage(0.5), c = coverage(1.0);
  EXPECT_GT(a, 0);
  EXPECT_GT(c, 0);
  EXPECT_GT(b, std::min(a, c) / 2);  // the part never vanishes mid-way
}

TEST_F(EllipsePair, BuildDataRoundTripsAndHostileBytesAreRefused) {
  ASSERT_EQ(build_.report.kind, TransitionKind::Morph);
  const std::string bytes = encodeTransition(build_.data);
  auto decoded = decodeTransition(bytes, "t.sdt");
  ASSERT_TRUE(decoded.ok()) << decoded.error().message();
  EXPECT_EQ(encodeTransition(*decoded), bytes);
  TransitionEvaluator a(build_.data), b(*decoded);
  TransitionFrame fa = a.makeFrame(), fb = b.makeFrame();
  a.evaluate(0.4, fa);
  b.evaluate(0.4, fb);
  EXPECT_EQ(std::memcmp(fa.vertices.data(), fb.vertices.data(), fa.vertices.size() * sizeof(TransitionVertex)), 0);

  for (std::size_t cut : {std::size_t{0}, std::size_t{5}, std::size_t{12}, bytes.size() / 3, bytes.size() - 1}) {
    auto truncated = decodeTransition(std::string_view(bytes).substr(0, cut), "t.sdt");
    ASSERT_FALSE(truncated.ok()) << cut;
    EXPECT_EQ(truncated.error().file, "t.sdt");
  }
  std::string newer = bytes;
  newer[8] = 99;  // version
  auto refused = decodeTransition(newer, "t.sdt");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().what.find("newer"), std::string::npos);
  // An absurd element count where the morph triangle array starts.
  std::string absurd = bytes;
  const std::size_t reasonSize = build_.data.reason.size();
  const std::size_t trianglesAt = 8 + 4 + 4 + 8 + reasonSize + 4 * 8 + 4 * 4;
  for (int k = 0; k < 8; ++k) absurd[trianglesAt + k] = static_cast<char>(0x7f);
  auto huge = decodeTransition(absurd, "t.sdt");
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.error().what.find("absurd"), std::string::npos) << huge.error().message();
  // A glue index that points outside the morph is caught by validation.
  TransitionData broken = build_.data;
  broken.targetMargin.glue[0] = broken.morphVertexCount() + 5;
  EXPECT_FALSE(decodeTransition(encodeTransition(broken), "t.sdt").ok());
}

TEST(Transition, MirroredDrawingsMorphSymmetrically) {
  // A lopsided egg (bulging up and to the right) and its mirror image, placed symmetrically about
  // x = 150.
  auto shape = [](double x, double y) {
    const double dx = x - 45, dy = y - 60;
    const double r = 38 * (1 + 0.15 * std::cos(std::atan2(dy, dx) + 0.7));
    return std::hypot(dx / 0.8, dy) <= r;
  };
  const Image a = paint(90, 120, shape);
  const Image b = paint(90, 120, [&](double x, double y) { return shape(90 - x, y); });
  const Drawing source = makeDrawing(a, std::nullopt, 1, {40, 20});
  const Drawing target = makeDrawing(b, std::nullopt, 0, {170, 20});
  const TransitionBuild built = buildTransition(side(source, 1, "s"), side(target, 0, "t"), {}, {});
  ASSERT_EQ(built.report.kind, TransitionKind::Morph) << built.report.reason;
  TransitionEvaluator evaluator(built.data);
  TransitionFrame frame = evaluator.makeFrame();
  evaluator.evaluate(0.5, frame);
  const Image half = render(frame, &a, &b, 300, 160);
  // Silhouette at t = 1/2 against its own mirror image about x = 150.
  int differ = 0, covered = 0;
  for (int y = 0; y < half.height; ++y) {
    for (int x = 0; x < half.width; ++x) {
      const bool here = half.alpha(x, y) > 0, there = half.alpha(half.width - 1 - x, y) > 0;
      covered += here;
      differ += here != there;
    }
  }
  ASSERT_GT(covered, 1000);
  EXPECT_LT(differ, covered / 50) << differ << " of " << covered << " pixels break the symmetry";
}

TEST(Transition, AbsentViewsFadeInsteadOfFailing) {
  const Drawing d = makeDrawing(ellipse(60, 60, 25, 25), std::nullopt, 1, {10, 10});
  TransitionSide none;
  const TransitionBuild out = buildTransition(side(d, 1, "p/front"), none, {}, {});
  EXPECT_EQ(out.report.kind, TransitionKind::FadeOut);
  const TransitionBuild in = buildTransition(none, side(d, 0, "p/front"), {}, {});
  EXPECT_EQ(in.report.kind, TransitionKind::FadeIn);
  EXPECT_EQ(buildTransition(none, none, {}, {}).report.kind, TransitionKind::Hidden);
  TransitionEvaluator evaluator(out.data);
  TransitionFrame frame = evaluator.makeFrame();
  evaluator.evaluate(0.25, frame);
  ASSERT_EQ(frame.layers.size(), 1u);
  EXPECT_FLOAT_EQ(frame.layers[0].opacity, 0.75f);
  const Image rendered = render(frame, &d.image, nullptr, 80, 80);
  EXPECT_NEAR(rendered.alpha(40, 40), 191, 1);  // 0.75 of opaque
}

TEST(Transition, BadMasksFallBackToAReportedCrossFade) {
  const Image body = ellipse(120, 120, 50, 50);
  const Drawing target = makeDrawing(body, mask(120, 120, [](double x, double) { return x < 80; }), 0, {0, 0});
  // A joint in two pieces, neither like the target's one piece (other heights and places): no
  // pair to morph, said with the drawing's name.
  const Drawing split =
      makeDrawing(body, mask(120, 120, [](double x, double y) { return x > 40 && (y < 25 || y > 95); }), 1, {0, 0});
  const TransitionBuild a = buildTransition(side(split, 1, "arm/front"), side(target, 0, "arm/front_right"), {}, {});
  EXPECT_EQ(a.report.kind, TransitionKind::CrossFade);
  EXPECT_NE(a.report.reason.find("arm/front"), std::string::npos) << a.report.reason;
  EXPECT_NE(a.report.reason.find("no piece"), std::string::npos) << a.report.reason;
  // An empty joint.
  const Drawing empty = makeDrawing(body, mask(120, 120, [](double, double) { return false; }), 1, {0, 0});
  const TransitionBuild b = buildTransition(side(empty, 1, "arm/front"), side(target, 0, "arm/front_right"), {}, {});
  EXPECT_EQ(b.report.kind, TransitionKind::CrossFade);
  EXPECT_NE(b.report.reason.find("empty"), std::string::npos) << b.report.reason;
  // The fallback still draws both drawings, blended by t.
  TransitionEvaluator evaluator(b.data);
  TransitionFrame frame = evaluator.makeFrame();
  evaluator.evaluate(0.5, frame);
  ASSERT_EQ(frame.layers.size(), 2u);
  EXPECT_FLOAT_EQ(frame.layers[0].opacity, 0.5f);
  EXPECT_FLOAT_EQ(frame.layers[1].opacity, 0.5f);
}

// Centroid of the opaque pixels of a render (alpha-weighted) in the columns [x0, x1).
Vec2 alphaCentroid(const Image& image, int x0 = 0, int x1 = 1 << 30) {
  double sx = 0, sy = 0, sum = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) {
      const double a = image.alpha(x, y);
      sx += a * x;
      sy += a * y;
      sum += a;
    }
  }
  return sum > 0 ? Vec2{sx / sum, sy / sum} : Vec2{-1, -1};
}

TEST(TransitionPieces, TwoLegsInOneDrawingMorphEachOntoItsPartnerEvenWhenTheySwapSides) {
  // A long and a short leg, side by side; after the turn they have swapped sides (the short one
  // passed in front). Each is matched by its height, not by its place, and morphs on its own.
  auto legs = [](double longX, double shortX) {
    return paint(140, 130, [=](double x, double y) {
      const bool longLeg = std::hypot((x - longX) / 9, (y - 65) / 55) <= 1;
      const bool shortLeg = std::hypot((x - shortX) / 9, (y - 85) / 35) <= 1;
      return longLeg || shortLeg;
    });
  };
  const Image a = legs(55, 85), b = legs(84, 58);
  const Drawing source = makeDrawing(a, std::nullopt, 1, {0, 0});
  const Drawing target = makeDrawing(b, std::nullopt, 0, {0, 0});
  const TransitionBuild built = buildTransition(side(source, 1, "legs/front"), side(target, 0, "legs/front_right"), {},
                                                TransitionBuildParams{.characterHeightPx = 130});
  ASSERT_EQ(built.report.kind, TransitionKind::Morph) << built.report.reason;
  EXPECT_TRUE(built.report.certified);
  EXPECT_EQ(built.report.morphPieces, 2);
  EXPECT_EQ(built.report.fadingPieces, 0);
  EXPECT_EQ(built.report.flippedTriangles, 0);
  ASSERT_EQ(built.data.pieces.size(), 2u);
  EXPECT_TRUE(validateTransition(built.data, "legs").ok());
  // Each piece ends on the leg of its own height: its t = 1 outline spans the target leg's rows.
  TransitionEvaluator evaluator(built.data);
  TransitionFrame frame = evaluator.makeFrame();
  evaluator.evaluate(1.0, frame);
  for (const MorphPiece& piece : built.data.pieces) {
    double top = 1e9, bottom = -1e9, sumX = 0;
    for (int v = piece.firstVertex; v < piece.firstVertex + piece.vertexCount; ++v) {
      top = std::min(top, evaluator.morphPositions()(v, 1));
      bottom = std::max(bottom, evaluator.morphPositions()(v, 1));
      sumX += evaluator.morphPositions()(v, 0);
    }
    const double meanX = sumX / piece.vertexCount;
    const bool isLong = top < 30;
    EXPECT_NEAR(meanX, isLong ? 84 : 58, 3) << "a leg ended on the other leg";
    EXPECT_NEAR(bottom, 120, 1);
  }
  // Both endpoints are the drawings themselves.
  int wrong = 0;
  evaluator.evaluate(0.0, frame);
  EXPECT_LE(compareWithDrawing(render(frame, &a, &b, 140, 130), a, {0, 0}, wrong), 3);
  EXPECT_EQ(wrong, 0);
  evaluator.evaluate(1.0, frame);
  EXPECT_LE(compareWithDrawing(render(frame, &a, &b, 140, 130), b, {0, 0}, wrong), 3);
  EXPECT_EQ(wrong, 0);
}

// A 200 x 130 drawing of an upright oval body (centre x0, half-width rx), with a sword (an 8 px bar
// right of it) or without.
Image bodyAndSword(double x0, double rx, bool sword) {
  return paint(200, 130, [=](double x, double y) {
    return std::hypot((x - x0) / rx, (y - 60) / 45) <= 1 || (sword && x > 100 && x < 108 && y > 20 && y < 100);
  });
}

// The transition from drawing a to drawing b (both at the origin, whole drawings as joints).
TransitionBuild buildPair(const Image& a, const Image& b) {
  const Drawing source = makeDrawing(a, std::nullopt, 1, {0, 0});
  const Drawing target = makeDrawing(b, std::nullopt, 0, {0, 0});
  return buildTransition(side(source, 1, "hero/front"), side(target, 0, "hero/front_right"), {},
                         TransitionBuildParams{.characterHeightPx = 130});
}

TEST(TransitionPieces, ASwordWithNoPartnerFadesOutAndMovesWithTheBody) {
  // A body with a sword beside it, turning to a view where the sword is hidden; the body moves
  // 24 px to the right. The sword is not matched: it fades and rides on the body meanwhile.
  const Image a = bodyAndSword(60, 22, true), b = bodyAndSword(84, 22, false);
  const TransitionBuild built = buildPair(a, b);
  ASSERT_EQ(built.report.kind, TransitionKind::Morph) << built.report.reason;
  EXPECT_EQ(built.report.morphPieces, 1);
  EXPECT_EQ(built.report.fadingPieces, 1);
  ASSERT_FALSE(built.report.warnings.empty());
  EXPECT_NE(built.report.warnings.front().message().find("fade out"), std::string::npos);
  EXPECT_GT(built.data.sourceFade.triangles.rows(), 0);
  EXPECT_EQ(built.data.targetFade.triangles.rows(), 0);
  TransitionEvaluator evaluator(built.data);
  TransitionFrame frame = evaluator.makeFrame();
  ASSERT_EQ(frame.layers.size(), 5u);
  // Half-way: the sword is drawn at half opacity, and has moved about half the body's shift.
  evaluator.evaluate(0.5, frame);
  EXPECT_FLOAT_EQ(frame.layers[3].opacity, 0.5f);
  const Image half = render(frame, &a, &b, 200, 130);
  const Vec2 sword = alphaCentroid(half, 112, 200);
  EXPECT_NEAR(sword.x, 104 + 12, 4) << "the sword stood still while the body turned";
  int faint = 0;
  for (int y = 30; y < 90; ++y) {
    const int alpha = half.alpha(static_cast<int>(std::lround(sword.x)), y);
    faint += alpha > 90 && alpha < 170;
  }
  EXPECT_GT(faint, 40) << "the sword is not half transparent";
  // At t = 0 it is the drawing itself.
  int wrong = 0;
  evaluator.evaluate(0.0, frame);
  EXPECT_LE(compareWithDrawing(render(frame, &a, &b, 200, 130), a, {0, 0}, wrong), 3);
  EXPECT_EQ(wrong, 0);
}

TEST(TransitionPieces, AFadingPieceMovesAsOneWhileTheBodyTurnsUnderIt) {
  // The body narrows as it turns (22 px to 11 px half-width), so the outline's local similarity
  // differs from one outline vertex to the next; the sword fading beside it must still move as
  // one rigid (similar) copy of itself, or its triangles shear and fold.
  const TransitionBuild built = buildPair(bodyAndSword(60, 22, true), bodyAndSword(84, 11, false));
  ASSERT_EQ(built.report.kind, TransitionKind::Morph) << built.report.reason;
  ASSERT_EQ(built.report.fadingPieces, 1);
  EXPECT_EQ(built.report.flippedTriangles, 0);
  const MarginLayer& sword = built.data.sourceFade;
  ASSERT_GT(sword.vertexCount(), 3);
  TransitionEvaluator evaluator(built.data);
  TransitionFrame frame = evaluator.makeFrame();
  for (double t : {0.25, 0.5, 0.75}) {
    evaluator.evaluate(t, frame);
    const Eigen::MatrixX2d& p = evaluator.marginPositions(2);
    // Least-squares similarity p = A x + B (complex A, B) from the rest positions.
    Eigen::MatrixXcd m(sword.vertexCount(), 2);
    Eigen::VectorXcd q(sword.vertexCount());
    for (int v = 0; v < sword.vertexCount(); ++v) {
      m(v, 0) = std::complex<double>(sword.rest(v, 0), sword.rest(v, 1));
      m(v, 1) = 1.0;
      q[v] = std::complex<double>(p(v, 0), p(v, 1));
    }
    const Eigen::VectorXcd fit = m.colPivHouseholderQr().solve(q);
    EXPECT_LT((m * fit - q).cwiseAbs().maxCoeff(), 1e-6) << "t " << t << ": the sword does not move as one";
    EXPECT_GT(std::abs(fit[0]), 0.5) << t;
  }
}

TEST(Transition, AnUncertifiableMapMorphsByArapAndSaysSo) {
  // A disc onto a thin horseshoe: the harmonic extension of the outline correspondence folds, so
  // keyframe 1 is untangled; no BDH fit of it certifies, and interpolating its own differentials
  // folds where the map creases. ARAP between the fold-free keyframes (per-triangle rotations)
  // does not: the piece morphs by ARAP, the warnings say why, and its frames are certified at
  // every t by the frame bound (frame_certificate.h) instead of BDH's.
  const Drawing disc = makeDrawing(ellipse(120, 120, 50, 50), std::nullopt, 1, {0, 0});
  const Image horseshoe = paint(120, 120, [](double x, double y) {
    const double r = std::hypot(x - 60, y - 60);
    return r < 55 && r > 40 && !(y > 60 && std::abs(x - 60) < 12);
  });
  const Drawing target = makeDrawing(horseshoe, std::nullopt, 0, {0, 0});
  const TransitionBuild built = buildTransition(side(disc, 1, "p/front"), side(target, 0, "p/front_right"), {}, {});
  ASSERT_EQ(built.report.kind, TransitionKind::Morph) << built.report.reason;
  EXPECT_TRUE(built.report.certified);
  EXPECT_EQ(built.report.flippedTriangles, 0);
  ASSERT_EQ(built.report.pieces.size(), 1u);
  EXPECT_EQ(built.report.pieces[0].keyframe, "untangled");
  EXPECT_EQ(built.report.pieces[0].interpolation, "arap");
  EXPECT_TRUE(built.report.pieces[0].certified);
  EXPECT_EQ(built.report.pieces[0].certificate, "frames");
  EXPECT_GT(built.report.pieces[0].certifiedMinSigma2, 0.0);
  EXPECT_LT(built.report.pieces[0].certifiedMaxK, 1.0);
  EXPECT_TRUE(certifyMorphPiece(built.data, 0).certified);
  ASSERT_EQ(built.data.pieces.size(), 1u);
  EXPECT_EQ(built.data.pieces[0].interpolation, PieceInterpolation::kArap);
  auto warned = [&](const std::string& fragment) {
    return std::any_of(built.report.warnings.begin(), built.report.warnings.end(),
                       [&](const Warning& w) { return w.what.find(fragment) != std::string::npos; });
  };
  EXPECT_TRUE(warned("no certified BDH fit"));
  EXPECT_TRUE(warned("ARAP interpolates"));
  // Its file is version 4 (an ARAP piece) and loads to the same frames.
  ASSERT_TRUE(validateTransition(built.data, "x").ok());
  EXPECT_EQ(transitionFormatVersionFor(built.data), 4u);
  const std::string bytes = encodeTransition(built.data);
  auto decoded = decodeTransition(bytes, "t.sdt");
  ASSERT_TRUE(decoded.ok()) << decoded.error().message();
  EXPECT_EQ(encodeTransition(*decoded), bytes);
  TransitionEvaluator a(built.data), b(*decoded);
  TransitionFrame fa = a.makeFrame(), fb = b.makeFrame();
  a.evaluate(0.4, fa);
  const long long before = cli::allocationCount();
  b.evaluate(0.4, fb);
  b.evaluate(0.6, fb);
  b.evaluate(0.4, fb);
  EXPECT_EQ(cli::allocationCount() - before, 0);
  EXPECT_EQ(std::memcmp(fa.vertices.data(), fb.vertices.data(), fa.vertices.size() * sizeof(TransitionVertex)), 0);
  // The ends are the drawings.
  for (const auto& [t, drawing] : {std::pair{0.0, &disc.image}, std::pair{1.0, &target.image}}) {
    b.evaluate(t, fb);
    int wrong = 0;
    EXPECT_LE(compareWithDrawing(render(fb, &disc.image, &target.image, 120, 120), *drawing, {0, 0}, wrong), 3) << t;
    EXPECT_EQ(wrong, 0) << t;
  }
  // View transitions do not accept line-search repairs: with reproduceInputKeyframes, a repaired
  // keyframe's residual would be blended in outside what its certificate covers.
  EXPECT_FALSE(TransitionBuildParams{}.bdh.repairByLineSearch);
  EXPECT_TRUE(TransitionBuildParams{}.bdh.reproduceInputKeyframes);
}

TEST(Transition, CrossingPinsAreIgnoredWithAWarning) {
  const Drawing source = makeDrawing(ellipse(100, 100, 40, 40), std::nullopt, 1, {0, 0});
  const Drawing target = makeDrawing(ellipse(100, 100, 35, 40), std::nullopt, 0, {0, 0});
  // Three pins whose order around the outline is reversed on the target.
  const std::vector<TransitionPin> pins = {{{90, 50}, {85, 50}}, {{50, 10}, {50, 90}}, {{10, 50}, {15, 50}}};
  const TransitionBuild built = buildTransition(side(source, 1, "s"), side(target, 0, "t"), pins, {});
  ASSERT_EQ(built.report.kind, TransitionKind::Morph) << built.report.reason;
  ASSERT_FALSE(built.report.warnings.empty());
  EXPECT_NE(built.report.warnings[0].what.find("cross"), std::string::npos);
}

TEST(Transition, APinMovesTheCorrespondence) {
  const Drawing source = makeDrawing(ellipse(100, 100, 40, 40), std::nullopt, 1, {0, 0});
  const Drawing target = makeDrawing(ellipse(100, 100, 40, 40), std::nullopt, 0, {0, 0});
  // Same disc: automatically the identity; a pin turns it by a quarter.
  const TransitionBuild plain = buildTransition(side(source, 1, "s"), side(target, 0, "t"), {}, {});
  const TransitionBuild pinned =
      buildTransition(side(source, 1, "s"), side(target, 0, "t"), {{{90, 50}, {50, 90}}}, {});
  ASSERT_EQ(plain.report.kind, TransitionKind::Morph);
  ASSERT_EQ(pinned.report.kind, TransitionKind::Morph) << pinned.report.reason;
  auto farthestTravel = [](const TransitionData& d) {
    double best = 0;
    for (int v = 0; v < d.morphVertexCount(); ++v)
      best = std::max(best, (d.morphUvTarget.row(v) - d.morphUvSource.row(v)).norm());
    return best;
  };
  EXPECT_LT(farthestTravel(plain.data), 2.0);
  EXPECT_GT(farthestTravel(pinned.data), 40.0);
}

// [SECTION] On the mannequin ---------------------------------------------------------------------

// The eight transitions of one part chain around the circle: t = 1 of k -> k+1 shows the same
// picture as t = 0 of k+1 -> k+2.
TEST(MannequinTransitions, EightTransitionsChainAroundTheCircle) {
  const auto projectFile = test::mannequinProject();
  auto loaded = loadProject(projectFile);
  ASSERT_TRUE(loaded.ok());
  const Project& project = loaded->project;
  int part = -1;
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    if (project.parts[p].name == "torso") part = static_cast<int>(p);
  }
  ASSERT_GE(part, 0);
  std::vector<Error> errors;
  const auto drawings = loadDrawings(project, projectFile, errors);
  ASSERT_TRUE(errors.empty());
  std::vector<PartViewMesh> meshes;
  for (View v : kAllViews) {
    auto m = meshPartView(project, projectFile, part, v, drawings, AlphaMeshParams{});
    ASSERT_TRUE(m.ok()) << m.error().message();
    meshes.push_back(std::move(*m));
  }
  const Part& p = project.parts[static_cast<std::size_t>(part)];
  std::vector<TransitionBuild> transitions;
  for (View from : kAllViews) {
    const View to = nextView(from);
    TransitionSide s{&meshes[static_cast<std::size_t>(viewIndex(from))].result.mesh,
                     1,
                     p.view(from).placement,
                     drawings(part, from)->width,
                     drawings(part, from)->height,
                     "torso/from"};
    TransitionSide t{&meshes[static_cast<std::size_t>(viewIndex(to))].result.mesh,
                     0,
                     p.view(to).placement,
                     drawings(part, to)->width,
                     drawings(part, to)->height,
                     "torso/to"};
    transitions.push_back(buildTransition(s, t, {}, {}));
    EXPECT_EQ(transitions.back().report.kind, TransitionKind::Morph) << transitions.back().report.reason;
    EXPECT_EQ(transitions.back().report.flippedTriangles, 0) << viewName(from);
  }
  const int w = project.canvasWidth, h = project.canvasHeight;
  for (int k = 0; k < kViewCount; ++k) {
    const int next = (k + 1) % kViewCount;
    const View mid = viewAt(k + 1);
    TransitionEvaluator ending(transitions[static_cast<std::size_t>(k)].data);
    TransitionEvaluator starting(transitions[static_cast<std::size_t>(next)].data);
    TransitionFrame a = ending.makeFrame(), b = starting.makeFrame();
    ending.evaluate(1.0, a);
    starting.evaluate(0.0, b);
    const Image& before = *drawings(part, viewAt(k));
    const Image& middle = *drawings(part, mid);
    const Image& after = *drawings(part, viewAt(k + 2));
    const Image end = render(a, &before, &middle, w, h), start = render(b, &middle, &after, w, h);
    int covered = 0;
    for (std::size_t i = 3; i < end.rgba.size(); i += 4) covered += end.rgba[i] > 0;
    // Both triangulate the same outline; only pixel centres exactly on an outline edge may differ.
    EXPECT_LE(differingPixels(end, start), covered / 1000 + 2) << viewName(mid);
    int wrong = 0;
    EXPECT_EQ(compareWithDrawing(end, middle, p.view(mid).placement, wrong), 0) << viewName(mid);
    EXPECT_EQ(wrong, 0) << viewName(mid);
  }
}

// [SECTION] Project build and cache --------------------------------------------------------------

TEST(ProjectBuild, CachesByContentAndRebuildsOnlyWhatARepaintedMaskTouches) {
  test::TempDir dir;
  const auto file = test::sampleCopy(dir.path(), 2, "small.json");
  auto loaded = loadProject(file);
  ASSERT_TRUE(loaded.ok());
  const Project& project = loaded->project;
  ProjectBuildParams params;
  int calls = 0;
  const ProjectBuild first = buildProject(project, file, params, [&](int done, int total) {
    EXPECT_LE(done, total);
    ++calls;
    return true;
  });
  EXPECT_TRUE(first.errors.empty());
  EXPECT_GT(calls, 0);
  ASSERT_EQ(first.transitions.size(), 16u);
  EXPECT_EQ(first.rebuilt, 16);
  EXPECT_EQ(first.reused, 0);
  EXPECT_TRUE(std::filesystem::exists(buildFolderFor(file) / "transitions"));

  const ProjectBuild second = buildProject(project, file, params);
  EXPECT_EQ(second.rebuilt, 0);
  EXPECT_EQ(second.reused, 16);
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_EQ(encodeTransition(second.transitions[i].data), encodeTransition(first.transitions[i].data));
    EXPECT_EQ(second.transitions[i].report.kind, first.transitions[i].report.kind);
  }

  // Repaint one mask of part 0 in view front: only front_left -> front and front -> front_right.
  const Part& part = project.parts[0];
  const std::string maskFile = part.view(View::Front).jointMasks[1];
  ASSERT_FALSE(maskFile.empty());
  auto maskImage = loadPng(dir.path() / maskFile);
  ASSERT_TRUE(maskImage.ok());
  for (int x = 0; x < maskImage->width / 4; ++x) maskImage->pixel(x, maskImage->height / 2)[3] = 0;
  ASSERT_TRUE(writeFileAtomic(dir.path() / maskFile, encodePng(*maskImage)).ok());
  const ProjectBuild third = buildProject(project, file, params);
  EXPECT_EQ(third.rebuilt, 2);
  EXPECT_EQ(third.reused, 14);
  for (const BuiltTransition& t : third.transitions) {
    const bool touched = t.part == 0 && (t.from == View::Front || t.to == View::Front);
    EXPECT_EQ(t.reused, !touched) << t.report.part << " " << viewName(t.from);
  }
}

TEST(ProjectBuild, CancelsAndKeepsWhatWasFinished) {
  test::TempDir dir;
  const auto file = test::sampleCopy(dir.path(), 1, "small.json");
  auto loaded = loadProject(file);
  ASSERT_TRUE(loaded.ok());
  ProjectBuildParams params;
  params.threads = 1;
  const ProjectBuild build = buildProject(loaded->project, file, params, [](int done, int) { return done < 3; });
  EXPECT_TRUE(build.cancelled);
  EXPECT_LT(build.transitions.size(), 8u);
}

TEST(ProjectBuild, AnUnreadableDrawingIsReportedAndTheRestStillBuilds) {
  test::TempDir dir;
  const auto file = test::sampleCopy(dir.path(), 1, "small.json");
  auto loaded = loadProject(file);
  ASSERT_TRUE(loaded.ok());
  const std::string drawing = loaded->project.parts[0].view(View::Left).drawing;
  ASSERT_TRUE(writeFileAtomic(dir.path() / drawing, std::string("not a png")).ok());
  const ProjectBuild build = buildProject(loaded->project, file, ProjectBuildParams{});
  ASSERT_FALSE(build.errors.empty());
  EXPECT_NE(build.errors[0].message().find("left.png"), std::string::npos) << build.errors[0].message();
  EXPECT_EQ(build.transitions.size(), 8u);
  int morphs = 0;
  for (const auto& t : build.transitions) morphs += t.report.kind == TransitionKind::Morph;
  EXPECT_GE(morphs, 5);
}

}  // namespace
}  // namespace standee::authoring
