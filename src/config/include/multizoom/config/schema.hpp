#pragma once
/// Run-time configuration: a schema of sections and typed keys against which a YAML file is
/// validated once at start-up. Unknown keys are errors that suggest the closest valid key; values
/// are type- and range-checked; defaults are filled in so that later code reads a complete tree.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace multizoom::config {

/// The type a key accepts.
enum class Kind {
  Double,      ///< a finite number
  Int,         ///< an integer
  Bool,        ///< true / false
  String,      ///< any scalar, kept as text
  DoubleList,  ///< a sequence of finite numbers (a single number is read as a list of one)
  Triple,      ///< a finite number, or a list of exactly 3 finite numbers
};

/// One key of a section.
struct Key {
  std::string name;                 ///< key name inside its section
  Kind kind = Kind::Double;         ///< accepted type
  std::optional<std::string> dflt;  ///< default as YAML text; none = required unless optional
  bool optional = false;            ///< may be absent without a default
  double min = -std::numeric_limits<double>::infinity();  ///< smallest allowed number
  double max = std::numeric_limits<double>::infinity();   ///< largest allowed number
  bool min_exclusive = false;                             ///< the minimum itself is not allowed
  std::string help;  ///< one line for documentation and messages
};

/// A key with a default (`dflt` as YAML text) or, when `dflt` is empty, an optional key without
/// one; numbers are checked against [min, max] (min excluded when `min_exclusive`).
Key key(std::string name, Kind kind, std::optional<std::string> dflt, std::string help,
        double min = -std::numeric_limits<double>::infinity(),
        double max = std::numeric_limits<double>::infinity(), bool min_exclusive = false);

/// A key that must be given.
Key required_key(std::string name, Kind kind, std::string help,
                 double min = -std::numeric_limits<double>::infinity(),
                 double max = std::numeric_limits<double>::infinity(), bool min_exclusive = false);

/// A named section holding keys; the section named "" holds top-level scalar keys.
struct Section {
  std::string name;       ///< section name ("" for top-level keys)
  std::vector<Key> keys;  ///< its keys
};

/// A whole configuration schema.
struct Schema {
  std::vector<Section> sections;  ///< sections in documentation order
  /// Adds a section, or appends keys to an existing section of the same name.
  void add(const Section& s);
};

/// Edit distance between two strings (used to suggest the closest valid key).
std::size_t edit_distance(const std::string& a, const std::string& b);

/// Closest candidate to `word`, or "" when none is reasonably close.
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

/// Parses a `section.key=value` override; the value is YAML (so lists like [1, 2] work). Throws
/// InputError naming the override when malformed.
std::pair<std::vector<std::string>, YAML::Node> parse_override(const std::string& text);

/// Loads a YAML file (InputError naming the file if missing or unparsable; an empty file is an
/// empty configuration).
YAML::Node load_file(const std::filesystem::path& file);

/// Applies `section.key=value` overrides, checks every key against the schema, fills defaults and
/// returns the complete tree. `origin` names the file in messages. Throws InputError.
YAML::Node validate(const Schema& schema, const YAML::Node& root, const std::string& origin,
                    const std::vector<std::string>& overrides = {});

/// Writes a YAML tree to a file atomically (temporary name, then rename). Throws RunError.
void write_yaml(const YAML::Node& node, const std::filesystem::path& file);

/// Reference documentation of every key of the schema, as Markdown: per section, in schema order,
/// a heading "### `section`" ("### top-level keys" for the section named "") and a table of key
/// (`section.key`), type, default ("required", or "(none)" for an optional key without one),
/// range ("> 0", ">= 1", "<= 2", "0 to 1", "> 0, <= 2") and meaning (the key's help, where a
/// mention of docs/PAGE.md[#anchor] becomes a link relative to the docs folder), each table
/// followed by an empty line. The text depends on the schema only (deterministic).
std::string document(const Schema& schema);

}  // namespace multizoom::config
