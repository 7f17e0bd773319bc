// The node library: definitions, the registry, making nodes, checking declarations.
#include <algorithm>
#include <cctype>
#include <set>

#include "nodes/node_declarations.h"
#include "nodes/snippets.h"

namespace loom::sg {
namespace {

// [SECTION] Names
constexpr std::string_view kVectorKindNames[] = {"direction", "point", "normal"};

std::string lower(std::string_view text) {
    std::string out(text);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

// [SECTION] Checking a definition
struct DefinitionChecker {
    const NodeDefinition& definition;
    Diagnostics problems;

    void fail(Code code, std::string message) {
        problems.push_back({code,
                            Severity::Error,
                            kNoNode,
                            {},
                            "node type '" + definition.type + "': " + std::move(message)});
    }

    void run() {
        if (definition.type.empty() || definition.type == kGroupType) {
            fail(Code::LibraryBadDefinition, "needs a type name other than Group");
        }
        std::vector<PortDefinition> inputs, outputs;
        std::string problem = definition.portsFor(definition.defaultSettings(), inputs, outputs);
        if (!problem.empty()) fail(Code::LibraryBadDefinition, problem);
        checkNames(inputs, outputs);
        for (const auto& port : inputs) checkInput(port);
        for (const auto& port : outputs) checkPort(port);
        checkEmission(inputs, outputs);
        for (const auto& setting : definition.settings) checkSetting(setting);
    }

    void checkNames(const std::vector<PortDefinition>& inputs,
                    const std::vector<PortDefinition>& outputs) {
        std::set<std::string> names;
        for (const auto* list : {&inputs, &outputs}) {
            for (const auto& port : *list) {
                if (port.name.empty() || !names.insert(port.name).second) {
                    fail(Code::LibraryBadDefinition,
                         "port names must be unique and not empty ('" + port.name + "')");
                }
            }
        }
        for (const auto& setting : definition.settings) {
            if (!names.insert(setting.name).second) {
                fail(Code::LibraryBadDefinition,
                     "setting '" + setting.name + "' has a port's name");
            }
        }
    }

    void checkPort(const PortDefinition& port) {
        if (port.space != Space::Generic && !isSpatial(port.type)) {
            fail(Code::LibraryBadDefinition, "'" + port.name + "' is a " +
                                                 std::string(typeName(port.type)) +
                                                 "; only vec3 slots have a space");
        }
        for (const auto& line : port.keywords) {
            if (line.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_ ") !=
                    std::string::npos ||
                line.empty()) {
                fail(Code::LibraryBadDefinition,
                     "keyword line '" + line + "' is not upper-case keywords");
            }
        }
    }

    void checkInput(const PortDefinition& port) {
        checkPort(port);
        std::string problem = valueProblem(port.type, port.defaultValue);
        if (!problem.empty()) {
            fail(Code::LibraryBadDefinition, "default of '" + port.name + "': " + problem);
        }
        if (port.binding.empty()) return;
        const BuiltinValue* builtin =
            port.binding[0] == '$' ? findBuiltin(port.binding.substr(1)) : nullptr;
        if (!builtin) {
            fail(Code::LibraryBadPlaceholder,
                 "'" + port.name + "' is bound to unknown built-in " + port.binding);
        } else if (!compatibility(builtin->type, port.type).allowed) {
            fail(Code::LibraryBadDefinition, "'" + port.name + "' cannot read " + port.binding);
        }
    }

    void checkEmission(const std::vector<PortDefinition>& inputs,
                       const std::vector<PortDefinition>& outputs) {
        bool expressions = !outputs.empty();
        for (const auto& port : outputs) expressions = expressions && !port.expression.empty();
        if (definition.glsl.empty() && !definition.emit && !expressions) {
            fail(Code::LibraryBadDefinition,
                 "emits no GLSL: give it `glsl` or an expression per output");
        }
        std::set<std::string> known;
        for (const auto* list : {&inputs, &outputs}) {
            for (const auto& port : *list) known.insert(port.name);
        }
        for (const auto& setting : definition.settings) known.insert(setting.name);
        std::vector<std::string> texts = {definition.glsl, definition.baseGlsl,
                                          definition.functions};
        for (const auto& port : outputs) texts.push_back(port.expression);
        for (const auto& text : texts) checkSnippet(text, known);
        for (const auto& setting : definition.settings) checkOptionsBuiltins(setting, texts);
    }

    void checkSnippet(const std::string& text, const std::set<std::string>& known) {
        for (const auto& p : placeholders(text)) {
            if (!known.count(p.name)) {
                fail(Code::LibraryBadPlaceholder, "{" + p.name + "} names no port or setting");
            }
        }
        std::string filled = substituteSettings(text, definition.defaultSettings());
        for (const auto& name : builtinReferences(filled)) {
            if (!findBuiltin(name)) {
                fail(Code::LibraryBadPlaceholder, "$" + name + " is not a built-in value");
            }
        }
    }

    // Every option of a choice must give snippets whose built-ins exist ($uv{Set}).
    void checkOptionsBuiltins(const SettingDefinition& setting,
                              const std::vector<std::string>& texts) {
        for (const auto& option : setting.options) {
            Settings settings = definition.defaultSettings();
            settings[setting.name] = option;
            for (const auto& text : texts) {
                for (const auto& name : builtinReferences(substituteSettings(text, settings))) {
                    if (!findBuiltin(name)) {
                        fail(Code::LibraryBadPlaceholder, setting.name + " '" + option +
                                                              "' needs $" + name +
                                                              ", which is not a built-in value");
                    }
                }
            }
        }
    }

    void checkSetting(const SettingDefinition& setting) {
        if (setting.options.empty()) return;
        auto* value = std::get_if<std::string>(&setting.defaultValue);
        if (!value || std::find(setting.options.begin(), setting.options.end(), *value) ==
                          setting.options.end()) {
            fail(Code::LibraryBadDefinition,
                 "the default of setting '" + setting.name + "' is not one of its options");
        }
    }
};

}  // namespace

std::string_view vectorKindName(VectorKind kind) {
    return kVectorKindNames[static_cast<int>(kind)];
}

std::optional<VectorKind> vectorKindFromName(std::string_view name) {
    for (int i = 0; i < 3; ++i) {
        if (kVectorKindNames[i] == name) return static_cast<VectorKind>(i);
    }
    return std::nullopt;
}

// [SECTION] Definitions
std::string NodeDefinition::portsFor(const Settings& values, std::vector<PortDefinition>& in,
                                     std::vector<PortDefinition>& out) const {
    in = inputs;
    out = outputs;
    return configure ? configure(values, in, out) : std::string();
}

Settings NodeDefinition::defaultSettings() const {
    Settings result;
    for (const auto& setting : settings) result[setting.name] = setting.defaultValue;
    return result;
}

std::string NodeDefinition::glslFor(const Settings& values, bool basePass) const {
    if (emit) return emit(values);
    if (basePass && !baseGlsl.empty()) return substituteSettings(baseGlsl, values);
    if (!glsl.empty()) return substituteSettings(glsl, values);
    std::vector<PortDefinition> in, out;
    portsFor(values, in, out);
    std::string text;
    for (const auto& port : out) {
        if (!text.empty()) text += '\n';
        text.append("{").append(port.name).append("} = ").append(port.expression).append(";");
    }
    return substituteSettings(text, values);
}

std::string NodeDefinition::functionsFor(const Settings& values) const {
    return substituteSettings(functions, values);
}

ConfigureFunction declare::outputsInSettingSpace() {
    return [](const Settings& settings, std::vector<PortDefinition>&,
              std::vector<PortDefinition>& outputs) -> std::string {
        auto it = settings.find("Space");
        auto* name = it == settings.end() ? nullptr : std::get_if<std::string>(&it->second);
        auto space = name ? spaceFromName(*name) : std::nullopt;
        if (!space) return "Space must name a space";
        for (auto& port : outputs) {
            if (isSpatial(port.type)) port.space = *space;
        }
        return "";
    };
}

// [SECTION] The registry
NodeLibrary NodeLibrary::builtIn() {
    NodeLibrary library;
    for (auto* declared : {inputNodes, mathNodes, channelNodes, textureNodes, transformNodes,
                           lightingNodes, outputNodes}) {
        for (auto& definition : declared()) library.add(std::move(definition));
    }
    return library;
}

const NodeDefinition* NodeLibrary::find(std::string_view type) const {
    auto it = mIndex.find(type);
    return it == mIndex.end() ? nullptr : &mDefinitions[it->second];
}

Diagnostics NodeLibrary::add(NodeDefinition definition) {
    Diagnostics problems = checkDefinition(definition);
    if (find(definition.type)) {
        problems.push_back({Code::LibraryDuplicateType,
                            Severity::Error,
                            kNoNode,
                            {},
                            "node type '" + definition.type + "' is already declared"});
    }
    if (hasErrors(problems)) return problems;
    mIndex[definition.type] = mDefinitions.size();
    mDefinitions.push_back(std::move(definition));
    return problems;
}

std::vector<const NodeDefinition*> NodeLibrary::search(std::string_view text) const {
    std::string needle = lower(text);
    std::vector<const NodeDefinition*> found;
    for (const auto& definition : mDefinitions) {
        bool hit = lower(definition.type).find(needle) != std::string::npos ||
                   lower(definition.category).find(needle) != std::string::npos;
        for (const auto& alias : definition.aliases) {
            hit = hit || lower(alias).find(needle) != std::string::npos;
        }
        if (hit) found.push_back(&definition);
    }
    return found;
}

Diagnostics checkDefinition(const NodeDefinition& definition) {
    if (definition.groupTemplate) return {};  // checked when the group file was read
    DefinitionChecker checker{definition, {}};
    checker.run();
    return checker.problems;
}

// [SECTION] Making nodes
Slot makeSlot(const PortDefinition& port, Direction direction) {
    Slot slot;
    slot.name = port.name;
    slot.direction = direction;
    slot.declaredType = slot.type = port.type;
    slot.declaredSpace = slot.space = port.space;
    slot.accepts = port.accepts;
    slot.typeGroup = port.typeGroup;
    slot.spaceGroup = port.spaceGroup;
    slot.normalized = port.normalized;
    if (direction == Direction::Input) {
        slot.binding = port.binding;
        slot.minComponents = port.minComponents;
        slot.value = port.defaultValue;
    }
    return slot;
}

Node makeNode(const NodeLibrary& library, std::string_view type, Diagnostics* problems) {
    const NodeDefinition* definition = library.find(type);
    Node node;
    node.type = std::string(type);
    if (!definition) {
        if (problems) {
            problems->push_back({Code::NodeUnknownType,
                                 Severity::Error,
                                 kNoNode,
                                 {},
                                 "no node type '" + node.type + "' in the library"});
        }
        return node;
    }
    if (definition->groupTemplate) return *definition->groupTemplate;
    configureNode(*definition, node, definition->defaultSettings());
    return node;
}

Slot makeGroupSlot(std::string name, Direction direction) {
    Slot slot;
    slot.name = std::move(name);
    slot.direction = direction;
    slot.accepts = ~TypeSet(0);
    slot.typeGroup = slot.spaceGroup = -1;
    return slot;
}

std::string configureNode(const NodeDefinition& definition, Node& node, const Settings& settings) {
    std::vector<PortDefinition> inputs, outputs;
    std::string problem = definition.portsFor(settings, inputs, outputs);
    if (!problem.empty()) return problem;
    auto rebuild = [](const std::vector<Slot>& old, const std::vector<PortDefinition>& ports,
                      Direction direction) {
        std::vector<Slot> slots;
        for (const auto& port : ports) {
            Slot slot = makeSlot(port, direction);
            auto it = std::find_if(old.begin(), old.end(),
                                   [&](const Slot& s) { return s.name == port.name; });
            if (it != old.end()) {
                if (valueProblem(slot.declaredType, it->value).empty()) slot.value = it->value;
                slot.connection = it->connection;
                slot.published = it->published;
                slot.displayName = it->displayName;
                slot.range = it->range;
            }
            slots.push_back(std::move(slot));
        }
        return slots;
    };
    node.inputs = rebuild(node.inputs, inputs, Direction::Input);
    node.outputs = rebuild(node.outputs, outputs, Direction::Output);
    node.settings = settings;
    return "";
}

}  // namespace loom::sg
