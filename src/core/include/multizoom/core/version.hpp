#pragma once
/// The code version and the git revision it was built from.
#include <string>

namespace multizoom {

/// "0.1.0 (git abc123def456)", written into every output file and printed by --version.
std::string code_version();

}  // namespace multizoom
