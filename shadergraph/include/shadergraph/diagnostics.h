#pragma once
// Diagnostics are values (docs/contributing.md, habit 6): every rule, operation and loader in
// the shader graph library collects all the problems it finds and returns them as
// `{code, severity, node, slot, message}`. Nothing throws on bad content. Codes come from one
// list, so tests (and the editor) match codes, never message text.
//
//     sg::Diagnostics problems;
//     auto material = sg::loadMaterial("silver.mat", library, {}, problems);
//     for (const auto& d : problems) std::cerr << d.format() << '\n';
#include <string>
#include <string_view>
#include <vector>

namespace loom::sg {

// Node ids are stable for the life of a graph (saved in the file, never reused while the
// graph's allocator runs). 0 means "no node" (and, as a scope, the top level of the graph).
using NodeId = int;
inline constexpr NodeId kNoNode = 0;

// X(Enum, "dotted.name"): the name is what tools print and what corpus files list.
#define LOOM_SG_DIAGNOSTIC_CODES(X)                                                               \
    /* files and JSON */                                                                          \
    X(FileNotFound, "file.not_found")                                                             \
    X(FileTooLarge, "file.too_large")                                                             \
    X(JsonSyntax, "json.syntax")              /* not JSON at all */                               \
    X(JsonShape, "json.shape")                /* a field of the wrong JSON kind */                \
    X(JsonUnknownField, "json.unknown_field") /* a key the format does not have */                \
    X(GraphMissing, "graph.missing")          /* a .mat without "graph" */                        \
    X(GraphVersion, "graph.version")          /* a schema version this build cannot read */       \
    /* nodes and slots */                                                                         \
    X(NodeUnknownType, "node.unknown_type")                                                       \
    X(NodeDuplicateId, "node.duplicate_id")                                                       \
    X(NodeBadId, "node.bad_id")                                                                   \
    X(NodeNotFound, "node.not_found") /* an operation names a missing node */                     \
    X(NodeBadStage, "node.bad_stage") /* not a stage name, or a stage for a group */              \
    X(SlotNotFound, "slot.not_found")                                                             \
    X(SlotDuplicateName, "slot.duplicate_name")                                                   \
    X(SlotInUse, "slot.in_use") /* a setting would remove a connected slot */                     \
    X(SettingUnknown, "setting.unknown")                                                          \
    X(SettingBadValue, "setting.bad_value")                                                       \
    X(ValueBadShape, "value.bad_shape")      /* e.g. two numbers for a vec3 */                    \
    X(ValueOutOfRange, "value.out_of_range") /* not finite, or beyond +-1e9 */                    \
    /* connection rules */                                                                        \
    X(ConnectionDangling, "connection.dangling")   /* names a node or slot that is gone */        \
    X(ConnectionDirection, "connection.direction") /* not output -> input in one scope */         \
    X(TypeMismatch, "type.mismatch")                                                              \
    X(SwizzleMask, "swizzle.bad_mask")                                                            \
    X(SpaceConflict, "space.conflict") /* two spaces meet without a Transform */                  \
    X(Cycle, "graph.cycle")                                                                       \
    /* groups and publishing */                                                                   \
    X(GroupEmpty, "group.empty")                                                                  \
    X(GroupScope, "group.scope") /* nodes of different levels */                                  \
    X(NotAGroup, "group.not_group")                                                               \
    X(PublishType, "publish.bad_type")       /* no material property for this type */             \
    X(PublishConnected, "publish.connected") /* a connected input has no value to publish */      \
    X(PublishOutput, "publish.output")       /* outputs publish onto groups only */               \
    X(PublishAlready, "publish.already")                                                          \
    X(PublishNot, "publish.not_published")                                                        \
    /* hostile content */                                                                         \
    X(LimitNodes, "limit.nodes")                                                                  \
    X(LimitDepth, "limit.depth")                                                                  \
    X(LimitSize, "limit.size") /* a string or array past its limit */                             \
    X(PathAbsolute, "path.absolute")                                                              \
    X(PathOutsideProject, "path.outside_project")                                                 \
    X(CustomDirective, "custom.directive") /* #include and friends in a Custom GLSL node */       \
    /* material properties */                                                                     \
    X(PropertyUnknown, "property.unknown") /* "properties" names no published slot */             \
    /* the compile graph */                                                                       \
    X(NoOutput, "graph.no_output")                                                                \
    X(SeveralOutputs, "graph.several_outputs")                                                    \
    /* the compiler */                                                                            \
    X(StageConflict, "compile.stage")         /* vertex-only work reads a fragment-only value */  \
    X(Interpolators, "compile.interpolators") /* more values cross the stages than fit */         \
    X(GlslError, "compile.glsl")              /* glslang's message for a node's generated code */ \
    /* the node library */                                                                        \
    X(LibraryBadDefinition, "library.bad_definition")                                             \
    X(LibraryDuplicateType, "library.duplicate_type")                                             \
    X(LibraryBadPlaceholder, "library.bad_placeholder")

enum class Code {
#define LOOM_SG_X(name, text) name,
    LOOM_SG_DIAGNOSTIC_CODES(LOOM_SG_X)
#undef LOOM_SG_X
};

enum class Severity { Error, Warning, Note };

struct Diagnostic {
    Code code;
    Severity severity = Severity::Error;
    NodeId node = kNoNode;  // the node at fault, kNoNode for file-level problems
    std::string slot;       // the slot at fault, empty when the whole node is
    std::string message;    // says what is wrong and, where it can, what to do instead

    // "error: node 12 slot 'A': message [type.mismatch]"
    std::string format() const;
    bool operator==(const Diagnostic&) const = default;
};

using Diagnostics = std::vector<Diagnostic>;

std::string_view codeName(Code code);
// The code whose name is `name`, or false.
bool codeFromName(std::string_view name, Code& code);
bool hasErrors(const Diagnostics& diagnostics);
bool hasCode(const Diagnostics& diagnostics, Code code);

}  // namespace loom::sg
