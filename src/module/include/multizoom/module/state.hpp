#pragma once
/// A module's typed checkpoint state (multizoom/core/module_state.hpp: core, so that the
/// checkpoint writer below the modules stores it).
#include "multizoom/core/module_state.hpp"

namespace multizoom::module {

/// A module's checkpoint state.
using State = ModuleState;
/// One value of it.
using Value = StateValue;

}  // namespace multizoom::module
