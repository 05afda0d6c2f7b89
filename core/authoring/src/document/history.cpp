#include "standee/authoring/document/history.h"

#include "standee/runtime/expected.h"

namespace standee::authoring {

void History::apply(EditDocument& document, std::unique_ptr<Command> command) {
  STANDEE_ASSERT(command != nullptr, "standee::authoring::History::apply(): null command");
  command->apply(document);
  undone_.clear();
  if (mergeOpen_ && !done_.empty() && done_.back().command->mergeWith(*command)) {
    done_.back().version = nextVersion_++;
    return;
  }
  mergeOpen_ = true;
  done_.push_back({std::move(command), nextVersion_++});
  if (done_.size() > limit_) {
    baseVersion_ = done_.front().version;
    done_.erase(done_.begin());
  }
}

bool History::undo(EditDocument& document) {
  if (done_.empty()) return false;
  Step step = std::move(done_.back());
  done_.pop_back();
  step.command->revert(document);
  undone_.push_back(std::move(step));
  mergeOpen_ = false;
  return true;
}

bool History::redo(EditDocument& document) {
  if (undone_.empty()) return false;
  Step step = std::move(undone_.back());
  undone_.pop_back();
  step.command->apply(document);
  done_.push_back(std::move(step));
  mergeOpen_ = false;
  return true;
}

void History::clear() {
  baseVersion_ = version();
  done_.clear();
  undone_.clear();
}

}  // namespace standee::authoring
