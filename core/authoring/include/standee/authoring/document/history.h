// Undo/redo for one document (style.md §2-3): every change is a Command applied through the
// document's History; one gesture is one command (drags merge into one); the dirty flag is a
// version compare against the version that was saved.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace standee::authoring {

class EditDocument;

class Command {
 public:
  virtual ~Command() = default;
  /// Menu text: "Undo <label>".
  [[nodiscard]] virtual std::string label() const = 0;
  virtual void apply(EditDocument& document) = 0;
  virtual void revert(EditDocument& document) = 0;
  /// Absorbs `next` (already applied) when both belong to one gesture, e.g. successive typed
  /// values of one field. Returns false to keep them as separate steps.
  virtual bool mergeWith(const Command& /*next*/) { return false; }
};

class History {
 public:
  explicit History(std::size_t limit = 1000) : limit_(limit) {}

  /// Applies `command` to `document` and records it (the redo steps are dropped). When it
  /// merges with the previous step, the two are one step with a new version.
  void apply(EditDocument& document, std::unique_ptr<Command> command);
  bool undo(EditDocument& document);
  bool redo(EditDocument& document);
  [[nodiscard]] bool canUndo() const { return !done_.empty(); }
  [[nodiscard]] bool canRedo() const { return !undone_.empty(); }
  [[nodiscard]] std::string undoLabel() const { return done_.empty() ? std::string() : done_.back().command->label(); }
  [[nodiscard]] std::string redoLabel() const {
    return undone_.empty() ? std::string() : undone_.back().command->label();
  }
  /// Identifies the document's content: equal versions, equal documents.
  [[nodiscard]] std::uint64_t version() const { return done_.empty() ? baseVersion_ : done_.back().version; }
  /// Every step stops merging with what comes next (call when a gesture ends).
  void closeGesture() { mergeOpen_ = false; }
  [[nodiscard]] std::size_t undoSteps() const { return done_.size(); }
  [[nodiscard]] std::size_t redoSteps() const { return undone_.size(); }
  void clear();

 private:
  struct Step {
    std::unique_ptr<Command> command;
    std::uint64_t version;
  };
  std::vector<Step> done_, undone_;
  std::size_t limit_;
  std::uint64_t nextVersion_ = 1;
  std::uint64_t baseVersion_ = 0;  // version of the state below the oldest kept step
  bool mergeOpen_ = true;
};

}  // namespace standee::authoring
