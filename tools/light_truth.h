#pragma once
// One light's truth-view counts as the `loom` commands print them: the same JSON fields for
// `loom shadowcheck --json` and `loom render --truth-view --json` (docs/shadows.md), and the
// light type's name.
#include <engine/truth_view.h>
#include <nlohmann/json.hpp>

namespace loom::tools {

const char* lightTypeName(LightType type);  // "directional", "point", "spot"

// {"light", "type", "covered_px", "mismatch_pct", "false_shadow_px", "false_lit_px", "iou",
//  "outside_band_px", "band_px", "reference_ms"}
nlohmann::json lightTruthJson(const LightTruth& light);

}  // namespace loom::tools
