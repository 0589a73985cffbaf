#pragma once
// The adaptive controller's fields of a study's "controller" object (docs/model.md section 19,
// X32-X40): "adaptive" (boolean, default false), "adaptation" {...} (the law's settings) and
// "sensor" {...} (the simulated angle measurement). Validated like every field: units in the
// names, ranges (docs/input_ranges.md), unknown fields refused.

#include "core/simulator.h"
#include "studies/io/json_fields.h"

namespace famvr {

/// Reads "adaptive", "adaptation" and "sensor" of the controller object `c` into `config`.
/// "adaptation" without "adaptive": true is refused (it would have no effect).
void ParseAdaptiveController(const FieldReader& c, SimulationConfig& config);

}  // namespace famvr
