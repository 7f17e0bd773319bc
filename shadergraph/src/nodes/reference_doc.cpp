// The node reference page (docs/nodes.md), generated from the declarations so it cannot
// drift from them (a test compares the file with this function's output).
#include <algorithm>
#include <cctype>
#include <map>

#include "shadergraph/library.h"

namespace loom::sg {
namespace {

const std::vector<std::string> kCategoryOrder = {"Input",     "Math",     "Channel", "Texture",
                                                 "Transform", "Lighting", "Output",  "Custom"};

// Pieces put together without `const char* + std::string`, which GCC 12 misreports
// (-Wrestrict) when inlined.
std::string join(std::initializer_list<std::string_view> pieces) {
    std::string out;
    for (auto piece : pieces) out.append(piece);
    return out;
}

std::string anchor(const std::string& heading) {
    std::string out;
    for (char c : heading) {
        if (std::isalnum(static_cast<unsigned char>(c))) {
            out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        } else if (c == ' ' || c == '-') {
            out += '-';
        }
    }
    return out;
}

std::string cell(std::string text) {
    std::string out;
    for (char c : text) {
        out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
    }
    return out;
}

std::string spaceCell(const PortDefinition& port) {
    if (!isSpatial(port.type)) return "—";
    std::string text(spaceName(port.space));
    if (port.normalized) text += ", unit";
    return text;
}

std::string defaultCell(const PortDefinition& port) {
    if (!port.binding.empty()) {
        const BuiltinValue* builtin = findBuiltin(port.binding.substr(1));
        std::string text = join({"`", port.binding, "`"});
        if (builtin) text += join({" (", builtin->description, ")"});
        return text;
    }
    if (std::holds_alternative<std::monostate>(port.defaultValue)) return "—";
    return join({"`", formatValue(port.defaultValue), "`"});
}

std::string notes(const PortDefinition& port) {
    std::vector<std::string> parts;
    if (!port.description.empty()) parts.push_back(port.description);
    if (port.range) {
        parts.push_back("slider " + formatValue(port.range->min) + " to " +
                        formatValue(port.range->max));
    }
    if (port.stage != Stage::Either) parts.push_back(std::string(stageName(port.stage)) + " stage");
    for (const auto& line : port.keywords) parts.push_back("keywords `" + line + "`");
    if (port.type == SlotType::Generic && port.accepts != kVectorTypes) {
        parts.push_back("also matrices");
    }
    std::string out;
    for (const auto& part : parts) out += (out.empty() ? "" : "; ") + part;
    return out;
}

void portTable(const char* title, const std::vector<PortDefinition>& ports, bool inputs,
               std::string& out) {
    if (ports.empty()) return;
    out += std::string("| ") + title + " | Type | Space |" + (inputs ? " Default |" : "") +
           " Notes |\n";
    out += inputs ? "|---|---|---|---|---|\n" : "|---|---|---|---|\n";
    for (const auto& port : ports) {
        out +=
            join({"| ", cell(port.name), " | ", typeName(port.type), " | ", spaceCell(port), " |"});
        if (inputs) out += join({" ", cell(defaultCell(port)), " |"});
        out += join({" ", cell(notes(port)), " |\n"});
    }
    out += "\n";
}

void settingsList(const NodeDefinition& d, std::string& out) {
    if (d.settings.empty()) return;
    out += "Settings:\n";
    for (const auto& s : d.settings) {
        out += "- **" + s.name + "** (default `" + formatValue(s.defaultValue) + "`";
        if (!s.options.empty()) {
            out += "; one of";
            for (const auto& o : s.options) out += " `" + o + "`";
        }
        out += "): " + s.description + "\n";
    }
    if (d.configure) {
        out += "\nThe ports follow the settings; the tables show them for the defaults.\n";
    }
    out += "\n";
}

void glslBlock(const NodeDefinition& d, std::string& out) {
    std::string glsl = d.glslFor(d.defaultSettings());
    out += "GLSL (for the default settings):\n\n```glsl\n" + glsl + "\n```\n\n";
    if (!d.baseGlsl.empty()) out += "In the Base pass:\n\n```glsl\n" + d.baseGlsl + "\n```\n\n";
}

void nodeSection(const NodeDefinition& d, std::string& out) {
    out += "### " + d.type + "\n\n" + d.description + "\n\n";
    if (!d.aliases.empty()) {
        out += "Also known as:";
        for (size_t i = 0; i < d.aliases.size(); ++i) out += (i ? ", " : " ") + d.aliases[i];
        out += ".\n\n";
    }
    if (d.groupTemplate) {
        out += "A saved group (" + d.source + "): adding it adds a copy of the group, " +
               std::to_string(d.groupTemplate->children.size()) + " nodes inside.\n\n";
    } else {
        out += "Stage: " + std::string(stageName(d.stage)) +
               ". Interpolates linearly: " + (d.linear ? "yes" : "no") + "." +
               (d.light ? " Reads the light being drawn." : "") +
               (d.source == "built-in" ? "" : " From `content/nodes/" + d.source + "`.") + "\n\n";
    }
    std::vector<PortDefinition> inputs, outputs;
    d.portsFor(d.defaultSettings(), inputs, outputs);
    portTable("Input", inputs, true, out);
    portTable("Output", outputs, false, out);
    settingsList(d, out);
    if (!d.groupTemplate) glslBlock(d, out);
}

std::map<std::string, std::vector<const NodeDefinition*>> byCategory(const NodeLibrary& library) {
    std::map<std::string, std::vector<const NodeDefinition*>> categories;
    for (const auto& d : library.definitions()) categories[d.category].push_back(&d);
    return categories;
}

std::vector<std::string> categoryOrder(
    const std::map<std::string, std::vector<const NodeDefinition*>>& categories) {
    std::vector<std::string> order;
    for (const auto& name : kCategoryOrder) {
        if (categories.count(name)) order.push_back(name);
    }
    for (const auto& [name, nodes] : categories) {
        if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
    }
    return order;
}

void header(const NodeLibrary& library, std::string& out) {
    out +=
        "# Node reference\n\n"
        "<!-- Generated by loom::sg::nodeReferenceMarkdown() "
        "(shadergraph/src/nodes/reference_doc.cpp)\n"
        "     from the node declarations and content/nodes/. Do not edit: regenerate with\n"
        "     LOOM_UPDATE_DOCS=1 build/bin/sg_library_test --gtest_filter='Docs.*' -->\n\n";
    out += std::to_string(library.definitions().size()) +
           " nodes, by category. Generic ports take the type (and space) of what they are "
           "connected to; a float connects into any vector or color. Unconnected inputs use "
           "their default, or the built-in value named there. See "
           "[shadergraph.md](shadergraph.md) for the rules and for adding nodes.\n\n";
    out +=
        "**Previews.** Every node with an output shows what it computes in the graph editor: "
        "maximize it (the button at the right of its title bar) and its preview draws the "
        "node's output as colour on a sphere, cube, plane or the selected object's mesh, "
        "framed on where the graph's Vertex Position puts the mesh. A group shows what feeds "
        "its first output; the node menu's **Preview output** chooses another. **P** (or "
        "**Preview on object** in the node menu) draws it on the selected object in the scene "
        "view, with the scene's lights and shadows ([editor.md](editor.md#the-shader-graph-panel))"
        ". The same image, headless: `loom preview content/materials/silver.mat --node Glossy "
        "-o glossy.png` (`--mesh cube`, `--slot Alpha`, `--size 128`).\n\n";
}

void builtinsTable(std::string& out) {
    out +=
        "## Built-in values\n\nWhat `$name` means in a snippet, and what unconnected inputs "
        "with a built-in default read. The compiler computes them in the stage a node lands "
        "in.\n\n| Name | Type | Space | Notes |\n|---|---|---|---|\n";
    for (const auto& b : builtinValues()) {
        std::string note = b.description;
        if (b.stage != Stage::Either) note += "; " + std::string(stageName(b.stage)) + " stage";
        if (!b.keywords.empty()) note += "; keywords `" + b.keywords.front() + "`";
        if (b.light) note += "; Light pass (Base pass: `" + b.baseGlsl + "`)";
        out += "| `$" + b.name + "` | " + std::string(typeName(b.type)) + " | " +
               (b.space == Space::Generic ? std::string("—") : std::string(spaceName(b.space))) +
               " | " + cell(note) + " |\n";
    }
    out += "\n";
}

}  // namespace

std::string nodeReferenceMarkdown(const NodeLibrary& library) {
    std::string out;
    header(library, out);
    auto categories = byCategory(library);
    auto order = categoryOrder(categories);
    out += "## Contents\n\n";
    for (const auto& name : order) {
        out += "- [" + name + "](#" + anchor(name) + "):";
        const auto& nodes = categories[name];
        for (size_t i = 0; i < nodes.size(); ++i) {
            out += std::string(i ? "," : "") + " [" + nodes[i]->type + "](#" +
                   anchor(nodes[i]->type) + ")";
        }
        out += "\n";
    }
    out += "- [Group](#group-nodes)\n- [Built-in values](#built-in-values)\n\n";
    for (const auto& name : order) {
        out += "## " + name + "\n\n";
        for (const auto* d : categories[name]) nodeSection(*d, out);
    }
    out +=
        "## Group nodes\n\nSelect nodes and group them: wires that cross the selection "
        "become the group's slots, published inner slots become slots of the group, and "
        "ungrouping puts everything back. A group is not in the library until it is saved "
        "as a definition (then it appears above, in its category).\n\n";
    builtinsTable(out);
    return out;
}

}  // namespace loom::sg
