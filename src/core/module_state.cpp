#include "multizoom/core/module_state.hpp"

#include <fmt/format.h>

#include "multizoom/core/error.hpp"

namespace multizoom {

void ModuleState::set(const std::string& key, StateValue v) {
  for (auto& [k, x] : entries)
    if (k == key) {
      x = std::move(v);
      return;
    }
  entries.emplace_back(key, std::move(v));
}

std::optional<StateValue> ModuleState::find(const std::string& key) const {
  for (const auto& [k, x] : entries)
    if (k == key) return x;
  return std::nullopt;
}

std::uint64_t ModuleState::get_u64(const std::string& key, std::uint64_t dflt) const {
  const auto v = find(key);
  if (!v) return dflt;
  if (const auto* u = std::get_if<std::uint64_t>(&*v)) return *u;
  throw InputError(
      fmt::format("checkpoint /Modules/{}/{}: expected an unsigned integer", module, key));
}

double ModuleState::get_double(const std::string& key, double dflt) const {
  const auto v = find(key);
  if (!v) return dflt;
  if (const auto* d = std::get_if<double>(&*v)) return *d;
  throw InputError(fmt::format("checkpoint /Modules/{}/{}: expected a number", module, key));
}

}  // namespace multizoom
