// Reads and validates the scenario's `formation` block (docs/scenario-reference.md "Formation") against the
// satellites already read: the chief and deputies exist, the allocation suits the number of deputies, the
// attitude realisation suits each member's hardware.
#pragma once
#include "scenario/scenario.h"
#include "scenario/yaml_schema.h"

namespace cs {

FormationSpec read_formation(const yaml_schema::Value& v, const Scenario& sc);

}  // namespace cs
