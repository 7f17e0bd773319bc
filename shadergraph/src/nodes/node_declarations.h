#pragma once
// Helpers for declaring nodes, and the lists of built-in nodes by category
// (src/nodes/nodes_*.cpp). NodeLibrary::builtIn() registers them all, in one place.
#include <string>
#include <vector>

#include "shadergraph/library.h"

namespace loom::sg {

std::vector<NodeDefinition> inputNodes();
std::vector<NodeDefinition> mathNodes();
std::vector<NodeDefinition> channelNodes();
std::vector<NodeDefinition> textureNodes();
std::vector<NodeDefinition> transformNodes();
std::vector<NodeDefinition> lightingNodes();
std::vector<NodeDefinition> outputNodes();

namespace declare {

// A generic input: any vector type, takes the type and space of what it is connected to.
inline PortDefinition generic(std::string name, Value value = 0.0, std::string description = {}) {
    PortDefinition port;
    port.name = std::move(name);
    port.defaultValue = std::move(value);
    port.description = std::move(description);
    return port;
}

// A concrete input.
inline PortDefinition input(std::string name, SlotType type, Value value = {},
                            std::string description = {}) {
    PortDefinition port = generic(std::move(name), std::move(value), std::move(description));
    port.type = type;
    return port;
}

// A vec3 input in the node's generic space, read from a built-in when unconnected.
inline PortDefinition direction(std::string name, std::string binding, std::string description) {
    PortDefinition port = input(std::move(name), SlotType::Vec3, {}, std::move(description));
    port.normalized = true;
    port.binding = std::move(binding);
    return port;
}

inline PortDefinition output(std::string name, SlotType type = SlotType::Generic,
                             std::string description = {}) {
    PortDefinition port;
    port.name = std::move(name);
    port.type = type;
    port.description = std::move(description);
    return port;
}

// An output computed by an expression (nodes with independent outputs).
inline PortDefinition computed(std::string name, SlotType type, std::string expression,
                               std::string description = {}) {
    PortDefinition port = output(std::move(name), type, std::move(description));
    port.expression = std::move(expression);
    return port;
}

inline SettingDefinition choice(std::string name, std::vector<std::string> options,
                                std::string description) {
    std::string first = options.front();
    return {std::move(name), std::move(options), first, std::move(description)};
}

inline SettingDefinition text(std::string name, std::string value, std::string description) {
    return {std::move(name), {}, std::move(value), std::move(description)};
}

// The space options of input nodes (Unity's Space dropdown); the first is the default.
inline SettingDefinition spaceChoice(std::vector<std::string> options) {
    return choice("Space", std::move(options), "the space the vector is given in");
}

// For nodes with a Space setting: every output takes the space the setting names.
ConfigureFunction outputsInSettingSpace();

}  // namespace declare
}  // namespace loom::sg
