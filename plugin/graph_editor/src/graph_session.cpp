// The graph editor's document: undo and redo over sg operations, and what each change touched.
#include "plugin/graph_session.h"

#include <algorithm>
#include <type_traits>

namespace loom::plugin {
namespace {

constexpr size_t kMaxUndoSteps = 1000;

using Change = GraphSession::Change;

bool publishedAtTopLevel(const sg::Document& document, const sg::SlotRef& ref) {
    const sg::Node* node = sg::findNode(document.graph, ref.node);
    const sg::Slot* slot = node ? node->findSlot(ref.slot) : nullptr;
    return slot && slot->published && sg::scopeOf(document.graph, ref.node) == sg::kNoNode;
}

}  // namespace

// [SECTION] Classifying changes
Change classifyChange(const sg::Document& document, const sg::Operation& operation,
                      std::vector<sg::SlotRef>* valueSlots) {
    return std::visit(
        [&](const auto& o) -> Change {
            using T = std::decay_t<decltype(o)>;
            if constexpr (std::is_same_v<T, sg::op::Move> || std::is_same_v<T, sg::op::SetLayout> ||
                          std::is_same_v<T, sg::op::Rename>) {
                return Change::Layout;
            } else if constexpr (std::is_same_v<T, sg::op::SetValue>) {
                if (!publishedAtTopLevel(document, o.slot)) return Change::Structure;
                if (valueSlots) valueSlots->push_back(o.slot);
                return Change::PublishedValue;
            } else if constexpr (std::is_same_v<T, sg::op::Batch>) {
                Change largest = Change::None;
                for (const auto& step : o.steps) {
                    largest = std::max(largest, classifyChange(document, step, valueSlots));
                }
                return largest;
            } else {
                return Change::Structure;
            }
        },
        operation.op);
}

// [SECTION] Undo and redo
GraphSession::GraphSession(const sg::NodeLibrary& library, sg::MaterialAsset asset,
                           std::filesystem::path file)
    : mLibrary(&library), mAsset(std::move(asset)), mFile(std::move(file)) {}

void GraphSession::changed(const sg::Operation& operation) {
    ++mRevision;
    mLastValueSlots.clear();
    mLastChange = classifyChange(mAsset.document, operation, &mLastValueSlots);
    if (mLastChange != Change::PublishedValue) mLastValueSlots.clear();
}

sg::EditResult GraphSession::apply(const sg::Operation& operation, const std::string& coalesce) {
    sg::EditResult result = sg::apply(mAsset.document, *mLibrary, operation);
    if (!result.applied) return result;
    bool continues = !coalesce.empty() && coalesce == mCoalesce && !mUndo.empty();
    if (!continues) {
        mUndo.push_back({result.inverse, sg::describe(operation)});
        if (mUndo.size() > kMaxUndoSteps) mUndo.erase(mUndo.begin());
    }
    mCoalesce = coalesce;
    mRedo.clear();
    changed(operation);
    return result;
}

bool GraphSession::undo() {
    return replay(mUndo, mRedo);
}

bool GraphSession::redo() {
    return replay(mRedo, mUndo);
}

// Applies the newest step of `from` and keeps its inverse in `to`.
bool GraphSession::replay(std::vector<Step>& from, std::vector<Step>& to) {
    if (from.empty()) return false;
    Step step = std::move(from.back());
    from.pop_back();
    mCoalesce.clear();
    sg::EditResult result = sg::apply(mAsset.document, *mLibrary, step.operation);
    if (!result.applied) return false;  // an inverse always applies; a bug otherwise
    to.push_back({result.inverse, step.description});
    changed(step.operation);
    return true;
}

std::string GraphSession::undoText() const {
    return mUndo.empty() ? std::string() : mUndo.back().description;
}

std::string GraphSession::redoText() const {
    return mRedo.empty() ? std::string() : mRedo.back().description;
}

sg::EditResult GraphSession::paste(std::string_view clipboard, sg::NodeId scope,
                                   std::optional<sg::Vec2> at) {
    sg::EditResult refused;
    auto batch = pasteOperation(mAsset.document, *mLibrary, clipboard, scope, at, mFile,
                                refused.diagnostics);
    if (!batch) return refused;
    return apply(std::move(*batch));
}

void GraphSession::reset(sg::MaterialAsset asset) {
    mAsset = std::move(asset);
    mUndo.clear();
    mRedo.clear();
    mCoalesce.clear();
    ++mRevision;
    mLastChange = Change::Structure;
    mLastValueSlots.clear();
}

}  // namespace loom::plugin
