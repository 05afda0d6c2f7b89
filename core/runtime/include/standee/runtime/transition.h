// One view transition of one part (product.md §1 zones, §2.2 step 2, §2.3, §2.4): the
// precomputed data (asset, read-only, shareable) and its per-frame evaluation (per instance,
// allocation-free) into draw data that a renderer or the software rasterizer consumes.
//
// A transition runs from view `from` (t = 0) to view `to` = nextView(from) (t = 1). Walking the
// other way evaluates the same transition at the same t, so the picture depends on t alone.
//
// Kinds:
//  * Morph: the joint region of the source drawing morphs (BDH) onto the joint region of the
//    target drawing; the source's margins ride on it and are cut where m > 1 - t, the target's
//    margins are glued to it and shown where m <= t. Joint vertices carry UVs into both drawings
//    and the fragment cross-dissolves by t. The joint may be several pieces (both legs in one
//    drawing), each a disk with its own BDH data (MorphPiece); a piece of either drawing with no
//    partner in the other rides on the morph like a margin and fades (sourceFade, targetFade).
//  * CrossFade: the fallback when no certified morph exists (reported by the build, never silent).
//  * FadeOut / FadeIn: the part is absent in the target / source view.
//  * Hidden: absent in both.
//
// Frame: canvas pixels (x right, y down), the frame of the project.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "standee/runtime/expected.h"
#include "standee/runtime/project.h"
#include "standee/runtime/shape_interpolation.h"

namespace standee {

enum class TransitionKind : std::uint8_t { Morph = 0, CrossFade = 1, FadeOut = 2, FadeIn = 3, Hidden = 4 };
std::string_view transitionKindName(TransitionKind kind);

inline constexpr int kMarginAnchors = 4;

/// The margins of one drawing for one transition, glued to the morph along the seam.
struct MarginLayer {
  Eigen::MatrixX2d rest;       ///< #M canvas positions in the drawing's own view.
  Eigen::MatrixX2d uv;         ///< #M drawing pixels (rest - placement).
  Eigen::VectorXd cut;         ///< #M margin coordinate m in [0, 1] (0 at the seam).
  Eigen::MatrixX3i triangles;  ///< Into the layer's vertices.
  /// #M: the morph vertex this vertex is glued to (it is the same point for every t), or -1.
  Eigen::VectorXi glue;
  /// Every vertex rides on up to kMarginAnchors morph outline vertices (its nearest along the
  /// margin's edges; a glued vertex on itself alone): p = c + a (x - r), where r and c are the
  /// weighted centres of the anchors at this layer's own keyframe and now, and a is their weighted
  /// best similarity (the outline's local similarity when the anchors are one point). Vertices so
  /// follow the local motion of the seam they hang from, and thin margins do not fold.
  /// #M x kMarginAnchors, index -1 = unused (weight 0); the weights of a vertex sum to 1.
  Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic> anchors;
  Eigen::MatrixXd anchorWeights;

  [[nodiscard]] int vertexCount() const { return static_cast<int>(rest.rows()); }
};

/// How a morph piece moves between its keyframes.
enum class PieceInterpolation : std::uint8_t {
  kBdh = 0,   ///< Its BDH data (certified, or the keyframe's own differentials).
  kArap = 1,  ///< ARAP between its keyframes (the morph UVs plus placements): no BDH data.
};

/// One piece of a morph: a disk of the morph mesh with its own interpolation. Its vertices
/// are the rows [firstVertex, firstVertex + vertexCount) of the morph arrays, its triangles the
/// morph triangles on them, its outline the entries [firstOutline, firstOutline + outlineCount)
/// of morphOutline (one closed loop); its BDH data indexes its vertices from 0.
struct MorphPiece {
  int firstVertex = 0, vertexCount = 0;
  int firstOutline = 0, outlineCount = 0;
  PieceInterpolation interpolation = PieceInterpolation::kBdh;
  BdhTransition bdh;  ///< kBdh: domain = the piece's rest positions in canvas pixels. kArap: empty.
  /// kArap: per triangle of the piece (morphPieceMesh order), a factor on its weight in the fit
  /// (ArapParams::triangleWeights); empty: 1 each.
  Eigen::VectorXd arapWeights;
};

/// The ARAP settings of an ARAP piece (its triangle weights).
ArapParams arapParamsOf(const MorphPiece& piece);

/// Everything the runtime needs for one transition of one part.
struct TransitionData {
  TransitionKind kind = TransitionKind::Hidden;
  std::string reason;  ///< Why this is not a Morph (empty for Morph, or for Fade/Hidden by absence).
  // The two drawings (for fades, cross-fades and the quads outside the zones).
  Vec2 sourcePlacement, targetPlacement;
  int sourceWidth = 0, sourceHeight = 0, targetWidth = 0, targetHeight = 0;
  // Morph only. The arrays hold every piece, one after the other.
  Eigen::MatrixX3i morphTriangles;  ///< Domain triangles (same orientation as the drawing mesh).
  Eigen::MatrixX2d morphUvSource;   ///< #V source drawing pixels (= position at t = 0 - source placement).
  Eigen::MatrixX2d morphUvTarget;   ///< #V target drawing pixels (= t = 1 position - target placement).
  std::vector<MorphPiece> pieces;   ///< At least one; they partition the morph vertices in order.
  /// Each piece's outline loop in order (interior on the left), the pieces one after the other.
  Eigen::VectorXi morphOutline;
  MarginLayer sourceMargin;  ///< Disappearing margins (source drawing).
  MarginLayer targetMargin;  ///< Appearing margins (target drawing).
  /// Pieces of the source (target) drawing with no partner in the other view: they ride on the
  /// morph like margins (cut 0) and fade out (in) with opacity 1 - t (t). Usually empty.
  MarginLayer sourceFade;
  MarginLayer targetFade;

  [[nodiscard]] int morphVertexCount() const { return static_cast<int>(morphUvSource.rows()); }
};

/// The mesh of one morph piece at keyframe `key` (0: t = 0, 1: t = 1), in canvas pixels, its
/// vertices indexed from 0.
TriMesh2 morphPieceMesh(const TransitionData& data, const MorphPiece& piece, int key);

/// What one layer of a part's draw data is.
enum class LayerKind : std::uint8_t {
  Morph = 0,          ///< Both textures, blended by `blend`.
  SourceMargin = 1,   ///< Source texture, kept where m <= cutThreshold.
  TargetMargin = 2,   ///< Target texture, kept where m <= cutThreshold.
  SourceDrawing = 3,  ///< The whole source drawing as a quad (fades and cross-fades).
  TargetDrawing = 4,
};

/// A renderer vertex: canvas position, UVs in source and target drawing pixels, margin coordinate.
struct TransitionVertex {
  float x, y;
  float u0, v0;
  float u1, v1;
  float m;
};

struct TransitionLayer {
  LayerKind kind = LayerKind::Morph;
  int firstIndex = 0;  ///< Into TransitionFrame::indices.
  int indexCount = 0;
  float blend = 0;         ///< Weight of the target texture (Morph).
  float opacity = 1;       ///< Multiplies the layer's alpha.
  float cutThreshold = 1;  ///< Fragments with m > cutThreshold are discarded; the layer is hidden if <= 0.
  [[nodiscard]] bool visible() const { return indexCount > 0 && opacity > 0 && cutThreshold > 0; }
};

/// Draw data of one part at one t. Sized once for its transition (TransitionEvaluator::makeFrame);
/// evaluate() then only overwrites it. Layers are in drawing order (first drawn first).
struct TransitionFrame {
  std::vector<TransitionVertex> vertices;
  std::vector<std::uint32_t> indices;
  std::vector<TransitionLayer> layers;
  double t = 0;
};

/// Checks sizes and indices of `data` (a package or cache file may be hostile). `file` names it.
Status validateTransition(const TransitionData& data, const std::string& file);

/// Per-frame working memory of transition evaluation: morph and margin positions, the outline's
/// local similarities, the BDH scratch. One per instance or thread; TransitionModel::reserve() it
/// for every model it will evaluate (it then fits the largest). Holds nothing between frames.
struct TransitionScratch {
  Eigen::MatrixX2d morph;  ///< Top #V rows: morph positions of the last evaluation.
  /// Top rows: margin positions (0 = source, 1 = target margin, 2 = source, 3 = target fade).
  Eigen::MatrixX2d margins[4];
  BdhScratch bdh;
  ArapScratch arap;
  /// Heap bytes held.
  [[nodiscard]] std::size_t bytes() const;
};

/// The shared, immutable evaluation data of one transition: the TransitionData (read, not
/// copied), the BDH model of a Morph, the outline index and the frame template (UVs, margin
/// coordinates, indices, layers). Every method is const, so one model serves any number of
/// instances on any number of threads, each with its own TransitionScratch and frames.
class TransitionModel {
 public:
  /// Precompute (the BDH tree and calibration). `data` must have passed validateTransition() and
  /// must outlive the model.
  explicit TransitionModel(const TransitionData& data);
  TransitionModel(const TransitionModel&) = delete;
  TransitionModel& operator=(const TransitionModel&) = delete;

  [[nodiscard]] const TransitionData& data() const { return data_; }
  /// A frame with the right sizes, indices and layers for this transition (a copy of the template).
  [[nodiscard]] TransitionFrame makeFrame() const { return template_; }
  [[nodiscard]] const TransitionFrame& frameTemplate() const { return template_; }
  /// Grows `scratch` to fit this model. Allocates.
  void reserve(TransitionScratch& scratch) const;
  /// Writes the draw data at t (clamped to [0, 1]) into `frame` (a copy of this model's template),
  /// using `scratch` (reserved for this model). `morph`, if not null, replaces the BDH morph: any
  /// MeshInterpolator on the same mesh from the rest positions to the t = 1 positions (the
  /// baselines of the quality report; it is the caller's, per instance). No allocation.
  /// At t = 0 and t = 1 the positions computed at construction are copied and `scratch` is not
  /// written, unless `fillScratch` (callers that read the scratch's positions).
  void evaluate(double t, TransitionScratch& scratch, TransitionFrame& frame, MeshInterpolator* morph = nullptr,
                bool fillScratch = false) const;
  /// The BDH model of a Morph's piece (null if not a Morph, out of range or an ARAP piece).
  [[nodiscard]] const BdhModel* bdh(std::size_t piece = 0) const {
    return piece < bdh_.size() ? bdh_[piece].get() : nullptr;
  }
  /// Heap bytes of the precomputed data and the template (not counting the TransitionData).
  [[nodiscard]] std::size_t bytes() const;

 private:
  /// How one margin vertex follows the morph, with all that does not depend on t folded in at
  /// construction (placeMargin()): on the morph vertex `glue`, or at p = c + alpha (x - r), where
  /// c = sum weight_k now(vertex_k) and alpha = sum coefficient_k now(vertex_k) is the anchors'
  /// weighted best similarity, or, when the anchors are one point, alpha = constant +
  /// inverse (now(next) - now(prev)), the outline's local similarity there.
  struct MarginFollow {
    int glue = -1;
    std::array<int, kMarginAnchors> vertex{};
    std::array<double, kMarginAnchors> weight{};
    std::array<std::complex<double>, kMarginAnchors> coefficient{};
    int next = -1, prev = -1;  // the outline neighbours of the similarity, or -1
    std::complex<double> inverse, constant;
    std::complex<double> offset;  // x - r
  };
  void prepareMarginFollow();
  void placeMargin(int layer, TransitionScratch& scratch) const;
  /// The morph and margin positions at t into frame.vertices, computed (the morph, then the
  /// margins that hang from it).
  void computePositions(double t, TransitionScratch& scratch, TransitionFrame& frame, MeshInterpolator* morph) const;

  /// The margin layer with index `layer` (0 source margin, 1 target margin, 2 source fade, 3 target fade).
  [[nodiscard]] const MarginLayer& layerData(int layer) const;

  const TransitionData& data_;
  std::vector<std::unique_ptr<const BdhModel>> bdh_;    // per piece (null: an ARAP piece)
  std::vector<std::unique_ptr<const ArapModel>> arap_;  // per piece (null: a BDH piece)
  std::array<std::vector<MarginFollow>, 4> follow_;     // per margin layer (layerData), per vertex
  TransitionFrame template_;
  /// Every vertex's (x, y) at t = 0 and t = 1 (a Morph): the keyframes are where every part sits
  /// outside the zones, so they are computed once, here, and copied per frame.
  std::array<std::vector<float>, 2> keyPositions_;
};

/// The largest distance (canvas pixels) between the draw-data vertices of two transitions of the
/// same layout (one, say, decoded from a quantised copy of the other) at t = k / steps,
/// k = 0..steps; infinity when their layouts (vertex counts, indices, layers) differ.
double maxTransitionPositionChange(const TransitionData& a, const TransitionData& b, int steps);

/// Evaluation of one transition on its own: a model (its own or a shared one) and its own scratch.
/// evaluate() allocates nothing. Not thread-safe on one object; share the model instead.
class TransitionEvaluator {
 public:
  /// `data` must have passed validateTransition(); it must outlive the evaluator. `morph`
  /// replaces the BDH interpolator of a Morph (any MeshInterpolator on the same mesh, from the
  /// rest positions to the t = 1 positions: the baselines of the quality report).
  explicit TransitionEvaluator(const TransitionData& data, std::unique_ptr<MeshInterpolator> morph = nullptr);
  /// Shares `model` (kept alive; its TransitionData must outlive the evaluator).
  explicit TransitionEvaluator(std::shared_ptr<const TransitionModel> model,
                               std::unique_ptr<MeshInterpolator> morph = nullptr);
  ~TransitionEvaluator();
  TransitionEvaluator(const TransitionEvaluator&) = delete;
  TransitionEvaluator& operator=(const TransitionEvaluator&) = delete;

  /// A frame with the right sizes, indices and layers for this transition.
  [[nodiscard]] TransitionFrame makeFrame() const { return model_->makeFrame(); }
  /// Writes the draw data at t (clamped to [0, 1]) into `frame` (from makeFrame()). No allocation.
  void evaluate(double t, TransitionFrame& frame);
  /// Morph vertex positions of the last evaluate() (#V x 2, canvas pixels); empty if not a Morph.
  [[nodiscard]] const Eigen::MatrixX2d& morphPositions() const { return scratch_.morph; }
  /// Positions of a margin layer's vertices from the last evaluate() (0 = source, 1 = target).
  [[nodiscard]] const Eigen::MatrixX2d& marginPositions(int layer) const { return scratch_.margins[layer]; }
  [[nodiscard]] const TransitionData& data() const { return model_->data(); }
  [[nodiscard]] const TransitionModel& model() const { return *model_; }

 private:
  std::shared_ptr<const TransitionModel> model_;
  std::unique_ptr<MeshInterpolator> morph_;
  TransitionScratch scratch_;
};

}  // namespace standee
