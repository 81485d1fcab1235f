#include "multizoom/core/version.hpp"

#include <string>

#include "multizoom/version.hpp"

namespace multizoom {

std::string code_version() {
  return std::string(kVersion) + " (git " + kGitRevision + ")";
}

}  // namespace multizoom
