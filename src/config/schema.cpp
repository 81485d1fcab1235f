#include "multizoom/config/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "multizoom/core/error.hpp"

namespace multizoom::config {

Key key(std::string name, Kind kind, std::optional<std::string> dflt, std::string help, double min,
        double max, bool min_exclusive) {
  Key k;
  k.name = std::move(name);
  k.kind = kind;
  k.dflt = std::move(dflt);
  k.optional = !k.dflt.has_value();
  k.min = min;
  k.max = max;
  k.min_exclusive = min_exclusive;
  k.help = std::move(help);
  return k;
}

Key required_key(std::string name, Kind kind, std::string help, double min, double max,
                 bool min_exclusive) {
  Key k = key(std::move(name), kind, std::nullopt, std::move(help), min, max, min_exclusive);
  k.optional = false;
  return k;
}

void Schema::add(const Section& s) {
  for (auto& existing : sections) {
    if (existing.name == s.name) {
      existing.keys.insert(existing.keys.end(), s.keys.begin(), s.keys.end());
      return;
    }
  }
  sections.push_back(s);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Accept suggestions within about half the word's length (typos, not unrelated words).
  if (best_d == std::string::npos || best_d > std::max<std::size_t>(2, (word.size() + 1) / 2))
    return "";
  return best;
}

std::pair<std::vector<std::string>, YAML::Node> parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected section.key=value", text));
  const std::string path = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& p : parts)
    if (p.empty()) throw InputError(fmt::format("--set '{}': empty name in '{}'", text, path));
  if (parts.size() > 2)
    throw InputError(
        fmt::format("--set '{}': '{}' is nested too deeply (use section.key)", text, path));
  if (value.empty()) throw InputError(fmt::format("--set '{}': missing value after '='", text));
  YAML::Node node;
  try {
    node = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("--set '{}': value is not valid YAML: {}", text, e.msg));
  }
  return {parts, node};
}

namespace {

// Refuses what yaml-cpp accepts but a configuration must not hold: a key given twice in one
// mapping (yaml-cpp keeps both and lookups see the first) and keys that are not scalars.
void check_mapping_keys(const YAML::Node& n, const std::string& file, const std::string& path) {
  if (n.IsMap()) {
    std::vector<std::string> seen;
    for (const auto& kv : n) {
      const YAML::Mark m = kv.first.Mark();
      if (!kv.first.IsScalar())
        throw InputError(
            fmt::format("{}: line {}, column {}: a key of '{}' is not a plain name "
                        "(a list or mapping used as a key)",
                        file, m.line + 1, m.column + 1, path.empty() ? "/" : path));
      const std::string k = kv.first.Scalar();
      const std::string full = path.empty() ? k : path + "." + k;
      if (std::find(seen.begin(), seen.end(), k) != seen.end())
        throw InputError(fmt::format("{}: line {}: key '{}' appears twice (give each key once)",
                                     file, m.line + 1, full));
      seen.push_back(k);
      check_mapping_keys(kv.second, file, full);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      check_mapping_keys(n[i], file, fmt::format("{}[{}]", path, i));
  }
}

}  // namespace

YAML::Node load_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw InputError(fmt::format("{}: configuration file not found", file.string()));
  if (std::filesystem::is_directory(file, ec))
    throw InputError(fmt::format("{}: is a directory, not a configuration file", file.string()));
  if (!std::filesystem::is_regular_file(file, ec))
    throw InputError(
        fmt::format("{}: not a regular file (a FIFO, socket or device?)", file.string()));
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot open configuration file", file.string()));
  try {
    YAML::Node root = YAML::Load(in);
    if (root.IsNull()) return YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap())
      throw InputError(
          fmt::format("{}: the configuration must be a mapping of sections", file.string()));
    check_mapping_keys(root, file.string(), "");
    return root;
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}: not valid YAML (line {}, column {}): {}", file.string(),
                                 e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

namespace {

std::string key_path(const Section& s, const Key& k) {
  return s.name.empty() ? k.name : s.name + "." + k.name;
}

std::string kind_name(Kind k) {
  switch (k) {
    case Kind::Double:
      return "a number";
    case Kind::Int:
      return "an integer";
    case Kind::Bool:
      return "true or false";
    case Kind::String:
      return "a string";
    case Kind::DoubleList:
      return "a list of numbers";
    case Kind::Triple:
      return "a number or a list of 3 numbers";
  }
  return "?";
}

bool read_number(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return true;
}

// Checks one number against the key's range; returns an error text or "".
std::string range_error(const Key& k, double v) {
  if (!std::isfinite(v)) return fmt::format("must be finite, got {}", v);
  if (k.min_exclusive ? !(v > k.min) : !(v >= k.min))
    return fmt::format("must be {} {}, got {}", k.min_exclusive ? ">" : ">=", k.min, v);
  if (!(v <= k.max)) return fmt::format("must be <= {}, got {}", k.max, v);
  return "";
}

// Validates one value; throws InputError naming `where`.
void check_value(const Key& k, const YAML::Node& n, const std::string& where) {
  auto fail = [&](const std::string& why) { throw InputError(fmt::format("{}: {}", where, why)); };
  auto scalar_text = [&]() {
    return n.IsScalar() ? "'" + n.Scalar() + "'"
                        : std::string("a ") + (n.IsSequence() ? "list"
                                               : n.IsMap()    ? "mapping"
                                                              : "null");
  };
  double v = 0;
  switch (k.kind) {
    case Kind::Double:
      if (!read_number(n, v))
        fail(fmt::format("expected {}, got {}", kind_name(k.kind), scalar_text()));
      if (auto e = range_error(k, v); !e.empty()) fail(e);
      break;
    case Kind::Int: {
      long long i = 0;
      bool ok = n.IsScalar();
      if (ok) {
        try {
          i = n.as<long long>();
        } catch (const YAML::Exception&) {
          ok = false;
        }
      }
      if (!ok) fail(fmt::format("expected {}, got {}", kind_name(k.kind), scalar_text()));
      if (auto e = range_error(k, static_cast<double>(i)); !e.empty()) fail(e);
      break;
    }
    case Kind::Bool: {
      bool ok = n.IsScalar();
      if (ok) {
        try {
          (void)n.as<bool>();
        } catch (const YAML::Exception&) {
          ok = false;
        }
      }
      if (!ok) fail(fmt::format("expected {}, got {}", kind_name(k.kind), scalar_text()));
      break;
    }
    case Kind::String:
      if (!n.IsScalar() || n.Scalar().empty())
        fail(fmt::format("expected {}, got {}", kind_name(k.kind), scalar_text()));
      if (n.Scalar().find('\0') != std::string::npos)
        fail("contains a NUL character (a path or name cannot hold one)");
      break;
    case Kind::DoubleList:
    case Kind::Triple: {
      if (n.IsScalar()) {
        if (!read_number(n, v))
          fail(fmt::format("expected {}, got {}", kind_name(k.kind), scalar_text()));
        if (auto e = range_error(k, v); !e.empty()) fail(e);
        break;
      }
      if (!n.IsSequence())
        fail(fmt::format("expected {}, got {}", kind_name(k.kind), scalar_text()));
      if (k.kind == Kind::Triple && n.size() != 3)
        fail(fmt::format("expected {}, got a list of {}", kind_name(k.kind), n.size()));
      for (std::size_t i = 0; i < n.size(); ++i) {
        if (!read_number(n[i], v)) fail(fmt::format("entry {} is not a number", i));
        if (auto e = range_error(k, v); !e.empty()) fail(fmt::format("entry {} {}", i, e));
      }
      break;
    }
  }
}

const Section* find_section(const Schema& s, const std::string& name) {
  for (const auto& sec : s.sections)
    if (sec.name == name) return &sec;
  return nullptr;
}

const Key* find_key(const Section& s, const std::string& name) {
  for (const auto& k : s.keys)
    if (k.name == name) return &k;
  return nullptr;
}

std::vector<std::string> valid_top_names(const Schema& s) {
  std::vector<std::string> names;
  for (const auto& sec : s.sections) {
    if (sec.name.empty())
      for (const auto& k : sec.keys) names.push_back(k.name);
    else
      names.push_back(sec.name);
  }
  return names;
}

std::vector<std::string> key_names(const Section& s) {
  std::vector<std::string> names;
  for (const auto& k : s.keys) names.push_back(k.name);
  return names;
}

std::string suggest(const std::string& word, const std::vector<std::string>& names) {
  const auto c = closest(word, names);
  return c.empty() ? fmt::format(" (valid: {})", fmt::join(names, ", "))
                   : fmt::format(" (did you mean '{}'?)", c);
}

}  // namespace

YAML::Node validate(const Schema& schema, const YAML::Node& input, const std::string& origin,
                    const std::vector<std::string>& overrides) {
  YAML::Node root = YAML::Clone(input);
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  const Section* top = find_section(schema, "");

  // Overrides first, so they are validated like everything else.
  for (const auto& text : overrides) {
    auto [path, value] = parse_override(text);
    const std::string origin_set = fmt::format("--set '{}'", text);
    if (path.size() == 1) {
      if (!top || !find_key(*top, path[0]))
        throw InputError(fmt::format("{}: unknown key '{}'{}", origin_set, path[0],
                                     suggest(path[0], valid_top_names(schema))));
      root[path[0]] = value;
      continue;
    }
    const Section* sec = find_section(schema, path[0]);
    if (!sec || path[0].empty())
      throw InputError(fmt::format("{}: unknown section '{}'{}", origin_set, path[0],
                                   suggest(path[0], valid_top_names(schema))));
    if (!find_key(*sec, path[1]))
      throw InputError(fmt::format("{}: unknown key '{}.{}'{}", origin_set, path[0], path[1],
                                   suggest(path[1], key_names(*sec))));
    if (root[path[0]] && !root[path[0]].IsMap())
      throw InputError(
          fmt::format("{}: section '{}' in {} is not a mapping", origin_set, path[0], origin));
    root[path[0]][path[1]] = value;
  }

  // Unknown sections and keys.
  if (!root.IsMap())
    throw InputError(fmt::format("{}: the configuration must be a mapping of sections", origin));
  check_mapping_keys(root, origin, "");
  for (const auto& kv : root) {
    const std::string name = kv.first.as<std::string>();
    if (top && find_key(*top, name)) continue;
    const Section* sec = name.empty() ? nullptr : find_section(schema, name);
    if (!sec)
      throw InputError(fmt::format("{}: unknown key '{}'{}", origin, name,
                                   suggest(name, valid_top_names(schema))));
    if (kv.second.IsNull()) continue;  // "section:" with nothing under it
    if (!kv.second.IsMap())
      throw InputError(fmt::format("{}: '{}' must be a mapping of keys", origin, name));
    for (const auto& inner : kv.second) {
      const std::string key = inner.first.as<std::string>();
      if (!find_key(*sec, key))
        throw InputError(fmt::format("{}: unknown key '{}.{}'{}", origin, name, key,
                                     suggest(key, key_names(*sec))));
    }
  }

  // Types, ranges, required keys, defaults.
  for (const auto& sec : schema.sections) {
    if (!sec.name.empty() && (!root[sec.name] || root[sec.name].IsNull()))
      root[sec.name] = YAML::Node(YAML::NodeType::Map);
    YAML::Node holder = sec.name.empty() ? root : root[sec.name];
    for (const auto& k : sec.keys) {
      const std::string where = fmt::format("{}: {}", origin, key_path(sec, k));
      if (holder[k.name] && !holder[k.name].IsNull()) {
        check_value(k, holder[k.name], where);
      } else if (k.dflt) {
        holder[k.name] = YAML::Load(*k.dflt);
      } else if (!k.optional) {
        throw InputError(fmt::format("{}: required key is missing ({})", where, k.help));
      } else if (holder[k.name]) {
        holder.remove(k.name);
      }
    }
  }
  return root;
}

void write_yaml(const YAML::Node& node, const std::filesystem::path& file) {
  const auto tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw RunError(fmt::format("{}: cannot write", tmp));
    YAML::Emitter em;
    em << node;
    out << em.c_str() << "\n";
    out.close();
    if (!out) {
      const std::string cause = std::strerror(errno);
      std::error_code rm;
      std::filesystem::remove(tmp, rm);
      throw RunError(fmt::format("{}: write failed: {}", tmp, cause));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec)
    throw RunError(fmt::format("{}: cannot rename to {}: {}", tmp, file.string(), ec.message()));
}

namespace {

// The type column of the reference tables (shorter than the words of the error messages).
std::string doc_kind_name(Kind k) {
  switch (k) {
    case Kind::Double:
      return "number";
    case Kind::Int:
      return "integer";
    case Kind::Bool:
      return "bool";
    case Kind::String:
      return "string";
    case Kind::DoubleList:
      return "list of numbers";
    case Kind::Triple:
      return "number or list of 3";
  }
  return "?";
}

// A range bound as a reader writes it: 0, 0.5, 4096, 1e6, 9e18 (shortest exact form).
std::string doc_number(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e6) return fmt::format("{:.0f}", v);
  if (v == std::floor(v)) {
    const int e = static_cast<int>(std::floor(std::log10(std::abs(v))));
    const double m = v / std::pow(10.0, e);
    if (m * std::pow(10.0, e) == v) return fmt::format("{}e{}", m, e);
  }
  return fmt::format("{}", v);
}

// The range column: "> 0", ">= 1", "<= 2", "0 to 1", "> 0, <= 2", or "" without bounds.
std::string doc_range(const Key& k) {
  const bool lo = std::isfinite(k.min), hi = std::isfinite(k.max);
  const std::string op = k.min_exclusive ? ">" : ">=";
  if (lo && hi)
    return k.min_exclusive ? fmt::format("> {}, <= {}", doc_number(k.min), doc_number(k.max))
                           : fmt::format("{} to {}", doc_number(k.min), doc_number(k.max));
  if (lo) return fmt::format("{} {}", op, doc_number(k.min));
  if (hi) return fmt::format("<= {}", doc_number(k.max));
  return "";
}

// Text made safe inside a Markdown table cell: '|' would end the cell.
std::string doc_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// The default column: the YAML scalar as written in a file (`out`, not `"out"`), a list as
// given; "required" or "(none)" without a default.
std::string doc_default(const Key& k) {
  if (!k.dflt) return k.optional ? "(none)" : "required";
  std::string text = *k.dflt;
  try {
    const YAML::Node n = YAML::Load(*k.dflt);
    if (n.IsScalar()) text = n.Scalar();
  } catch (const YAML::Exception&) {
  }
  return fmt::format("`{}`", doc_cell(text));
}

bool is_page_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

// The length of a page mention "docs/PAGE.md" or "docs/PAGE.md#anchor" at `at` of `text`, 0 if
// there is none there (the mention must start a word).
std::size_t page_mention(const std::string& text, std::size_t at) {
  if (text.compare(at, 5, "docs/") != 0 || (at > 0 && is_page_char(text[at - 1]))) return 0;
  std::size_t end = at + 5;
  while (end < text.size() && is_page_char(text[end])) ++end;
  if (end == at + 5 || text.compare(end, 3, ".md") != 0) return 0;
  end += 3;
  if (end < text.size() && text[end] == '#') {
    std::size_t a = end + 1;
    while (a < text.size() && is_page_char(text[a])) ++a;
    if (a > end + 1) end = a;
  }
  return end - at;
}

// The meaning column: the help text with every mention of a documentation page, docs/PAGE.md or
// docs/PAGE.md#anchor, made a link relative to the docs folder (where the page lives).
std::string doc_help(const std::string& help) {
  const std::string text = doc_cell(help);
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (const std::size_t n = page_mention(text, i); n > 0) {
      const std::string target = text.substr(i + 5, n - 5);
      out += fmt::format("[{}]({})", target.substr(0, target.find('#')), target);
      i += n;
    } else {
      out += text[i++];
    }
  }
  return out;
}

}  // namespace

std::string document(const Schema& schema) {
  std::string out;
  for (const auto& sec : schema.sections) {
    out += sec.name.empty() ? "### top-level keys\n\n" : fmt::format("### `{}`\n\n", sec.name);
    out += "| key | type | default | range | meaning |\n|---|---|---|---|---|\n";
    for (const auto& k : sec.keys)
      out += fmt::format("| `{}` | {} | {} | {} | {} |\n", key_path(sec, k), doc_kind_name(k.kind),
                         doc_default(k), doc_range(k), doc_help(k.help));
    out += "\n";
  }
  return out;
}

}  // namespace multizoom::config
