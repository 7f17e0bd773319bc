#pragma once
// Diagnostics are values (docs/contributing.md, habit 6): every loader collects all the
// problems it can find and returns them; none of them throws on bad content. Codes come from
// one list, so tests assert codes, never message text.
//
//     std::vector<loom::Diagnostic> problems;
//     auto effect = loom::loadEffectFile("glossy.shader", problems);
//     for (auto& d : problems) std::cerr << d.format() << '\n';
#include <string>
#include <string_view>
#include <vector>

namespace loom {

// X(Enum, "dotted.name"): the name is what `loom check` prints and what tests may match.
#define LOOM_DIAGNOSTIC_CODES(X)                                                                   \
    /* files */                                                                                    \
    X(FileNotFound, "file.not_found")                                                              \
    X(FileUnreadable, "file.unreadable")                                                           \
    /* the project's boundary (docs/project.md): the target is never opened */                     \
    X(PathAbsolute, "path.absolute")              /* a reference as an absolute path */            \
    X(PathOutsideProject, "path.outside_project") /* climbs or links out of the root */            \
    X(PathInvalid, "path.invalid")                /* a control character in a path */              \
    /* limits (docs/project.md, "Limits"): content past them is refused, not loaded */             \
    X(LimitFileSize, "limit.file_size")                                                            \
    X(LimitDepth, "limit.depth")          /* JSON nested too deep */                               \
    X(LimitImageSize, "limit.image_size") /* width x height, before decoding */                    \
    X(LimitTriangles, "limit.triangles")                                                           \
    X(LimitShadowLights, "limit.shadow_lights") /* shadow maps past the budget */                  \
    X(LimitDecodedSize, "limit.decoded_size")   /* Draco / meshopt data past the budget */         \
    /* effect files: structure */                                                                  \
    X(EffectSyntax, "effect.syntax")                    /* unexpected token */                     \
    X(EffectUnclosedBlock, "effect.unclosed_block")     /* '{' without '}' */                      \
    X(EffectUnexpectedBrace, "effect.unexpected_brace") /* '}' without '{' */                      \
    X(EffectUnclosedString, "effect.unclosed_string")                                              \
    X(EffectUnknownBlock, "effect.unknown_block")    /* e.g. `Pas {` */                            \
    X(EffectUnknownState, "effect.unknown_state")    /* e.g. `Blendd One One` */                   \
    X(EffectBadStateValue, "effect.bad_state_value") /* e.g. `Cull Sideways` */                    \
    X(EffectBadTag, "effect.bad_tag")                /* unknown LightMode / Queue value */         \
    X(EffectBadProperty, "effect.bad_property")      /* malformed property line */                 \
    X(EffectBadPropertyType, "effect.bad_property_type")                                           \
    X(EffectBadPropertyDefault, "effect.bad_property_default")                                     \
    X(EffectDuplicateProperty, "effect.duplicate_property")                                        \
    X(EffectNoSubShader, "effect.no_subshader")                                                    \
    X(EffectNoPass, "effect.no_pass")                                                              \
    X(EffectMissingName, "effect.missing_name") /* `Shader {` without a name */                    \
    /* effect files: programs */                                                                   \
    X(EffectUnclosedProgram, "effect.unclosed_program") /* GLSLPROGRAM without ENDGLSL */          \
    X(EffectNoProgram, "effect.no_program")             /* Pass without GLSLPROGRAM */             \
    X(EffectMissingStage, "effect.missing_stage")       /* no #ifdef VERTEX or FRAGMENT */         \
    X(EffectBadPragma, "effect.bad_pragma")             /* multi_compile without keywords */       \
    X(EffectBadKeyword, "effect.bad_keyword")           /* not an identifier */                    \
    X(EffectDuplicateKeyword, "effect.duplicate_keyword")                                          \
    X(EffectTooManyVariants, "effect.too_many_variants")                                           \
    X(EffectIncludeNotFound, "effect.include_not_found")                                           \
    X(EffectIncludeCycle, "effect.include_cycle")                                                  \
    X(GlslError, "glsl.error") /* reported by glslang */                                           \
    X(GlslWarning, "glsl.warning")                                                                 \
    X(GlslLinkError, "glsl.link_error")                                                            \
    /* materials */                                                                                \
    X(MaterialBadJson, "material.bad_json")                                                        \
    X(MaterialNoShader, "material.no_shader")                                                      \
    X(MaterialBadShader, "material.bad_shader") /* the named effect has errors */                  \
    X(MaterialUnknownProperty, "material.unknown_property")                                        \
    X(MaterialBadValue, "material.bad_value")                                                      \
    X(MaterialUnknownKeyword, "material.unknown_keyword")                                          \
    X(MaterialImport, "material.import")        /* an importer's problem (a graph node's) */       \
    X(MaterialBadParent, "material.bad_parent") /* not a path, or the parent has errors */         \
    X(MaterialParentNotFound, "material.parent_not_found")                                         \
    X(MaterialParentCycle, "material.parent_cycle") /* a.mat -> b.mat -> a.mat */                  \
    /* textures */                                                                                 \
    X(TextureNotFound, "texture.not_found")                                                        \
    X(TextureBadImage, "texture.bad_image")                                                        \
    X(TextureBadCube, "texture.bad_cube")                                                          \
    /* glTF scenes */                                                                              \
    X(GltfParse, "gltf.parse") /* tinygltf refused the file */                                     \
    X(GltfBadAccessor, "gltf.bad_accessor")                                                        \
    X(GltfBadMesh, "gltf.bad_mesh")                                                                \
    X(GltfBadNode, "gltf.bad_node")                                                                \
    X(GltfBadLight, "gltf.bad_light")                                                              \
    X(GltfUnsupported, "gltf.unsupported")          /* e.g. points/lines primitives */             \
    X(GltfMissingMaterial, "gltf.missing_material") /* extras.material file not found */           \
    X(GltfBadExtras, "gltf.bad_extras")                                                            \
    X(GltfBadCompression, "gltf.bad_compression") /* a Draco / meshopt block that won't decode */  \
    /* glTF validation (Khronos validator classes) */                                              \
    X(GltfType, "gltf.type")                          /* a JSON value of the wrong type */         \
    X(GltfRequired, "gltf.required")                  /* a required property missing, or empty */  \
    X(GltfEnum, "gltf.enum")                          /* not one of the allowed values */          \
    X(GltfRange, "gltf.range")                        /* a number outside its allowed range */     \
    X(GltfReference, "gltf.reference")                /* an index into a missing array element */  \
    X(GltfScene, "gltf.scene")                        /* `scene` names no scene */                 \
    X(GltfTexcoord, "gltf.texcoord")                  /* a texture's TEXCOORD_n is missing */      \
    X(GltfMissingAttribute, "gltf.missing_attribute") /* a material reads what a mesh lacks */     \
    X(GltfNonFinite, "gltf.non_finite")               /* NaN or infinity in an accessor */         \
    X(GltfBounds, "gltf.bounds")                      /* accessor min/max missing or wrong */      \
    X(GltfNonUnit, "gltf.non_unit")                   /* a normal, tangent or rotation not unit */ \
    /* the editor */                                                                               \
    X(EditorMessage, "editor.message") /* "saved ...", notes to the user */

enum class DiagnosticCode {
#define LOOM_X(name, text) name,
    LOOM_DIAGNOSTIC_CODES(LOOM_X)
#undef LOOM_X
};

enum class Severity { Error, Warning, Note };

// Where a problem is: a file and a 1-based line and column (0 when unknown).
struct SourceLocation {
    std::string file;
    int line = 0;
    int column = 0;
};

// Who found a problem the engine passes on: the producer's own code name and the node at
// fault, as plain data, so the engine can show them without knowing the producer (a graph
// material's diagnostics come from the shader graph: origin {"graph.cycle", 7, "Multiply"}).
// Empty and 0 when the engine found the problem itself.
struct DiagnosticOrigin {
    std::string code;       // the producer's code name, e.g. "type.mismatch"
    int node = 0;           // the producer's node id; 0 for none
    std::string nodeTitle;  // the node's title, empty when unknown
    std::string slot;       // the slot at fault, empty when the whole node is

    bool empty() const { return code.empty() && node == 0 && slot.empty(); }
};

struct Diagnostic {
    DiagnosticCode code;
    Severity severity = Severity::Error;
    SourceLocation where;
    std::string message;
    std::string sourceLine;  // the offending line, quoted under the message with a caret
    DiagnosticOrigin origin;

    // "file:line:col: error: message [code]\n    the line\n    ^"; with an origin,
    // "file: error: node 7 'Multiply' slot 'A': message [type.mismatch] [material.import]".
    std::string format() const;
};

std::string_view codeName(DiagnosticCode code);
std::string_view severityName(Severity severity);  // "error", "warning", "note"
bool hasErrors(const std::vector<Diagnostic>& diagnostics);

// Makes a diagnostic at `line`/`column` of `text` (1-based), quoting that line.
Diagnostic makeDiagnostic(DiagnosticCode code, Severity severity, std::string_view file,
                          std::string_view text, int line, int column, std::string message);

}  // namespace loom
