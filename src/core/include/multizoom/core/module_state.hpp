#pragma once
/// Typed state a module keeps across a restart: integers as integers, numbers, text. The driver
/// writes each module's state as the checkpoint group /Modules/<name> (one attribute per entry)
/// and hands it back at resume.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace multizoom {

/// One value of a module's state.
using StateValue = std::variant<std::uint64_t, double, std::string>;

/// A module's checkpoint state: named typed values, in insertion order.
struct ModuleState {
  std::string module;                                       ///< the module's name (group name)
  std::vector<std::pair<std::string, StateValue>> entries;  ///< name, value

  /// Sets (or adds) an entry.
  void set(const std::string& key, StateValue v);
  /// The entry, or nullopt when absent.
  std::optional<StateValue> find(const std::string& key) const;
  /// An unsigned integer entry, or `dflt` when absent. Throws InputError if of another type.
  std::uint64_t get_u64(const std::string& key, std::uint64_t dflt) const;
  /// A number entry, or `dflt` when absent. Throws InputError if of another type.
  double get_double(const std::string& key, double dflt) const;
};

}  // namespace multizoom
