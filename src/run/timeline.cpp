#include "multizoom/run/timeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "multizoom/core/error.hpp"

namespace multizoom::run {

namespace {
constexpr const char* kHeader =
    "step,time,dt,E_kin,E_pot,E_therm,E_total,p_x,p_y,p_z,wall_s,sum_m_abs_v,E_clamp\n";
}

Timeline::Timeline(const std::filesystem::path& file, long long restart_step,
                   const std::vector<std::string>& extra)
    : file_(file), extra_(extra.size()) {
  std::string header = kHeader;
  header.pop_back();  // the newline
  for (const auto& name : extra) header += "," + name;
  std::vector<std::string> kept;
  if (restart_step >= 0) {
    std::ifstream in(file);
    std::string line, old_header;
    bool first = true;
    while (std::getline(in, line)) {
      if (first) {
        first = false;
        old_header = line;
        continue;  // header
      }
      if (line.empty()) continue;
      char* end = nullptr;
      const long long step = std::strtoll(line.c_str(), &end, 10);
      if (end == line.c_str() || *end != ',') continue;  // not a data row: dropped
      if (step <= restart_step) kept.push_back(line);
    }
    // A restart with other modules (other columns): the kept rows' fields are moved under the new
    // header by column name, empty where a column is new.
    if (!old_header.empty() && old_header != header) {
      const auto split = [](const std::string& text) {
        std::vector<std::string> f;
        std::stringstream ss(text);
        std::string x;
        while (std::getline(ss, x, ',')) f.push_back(x);
        return f;
      };
      const auto from = split(old_header), to = split(header);
      for (auto& row : kept) {
        const auto v = split(row);
        std::string out;
        for (std::size_t j = 0; j < to.size(); ++j) {
          const auto it = std::find(from.begin(), from.end(), to[j]);
          const std::size_t k = static_cast<std::size_t>(it - from.begin());
          out += (j ? "," : "") + (it != from.end() && k < v.size() ? v[k] : std::string());
        }
        row = out;
      }
    }
  }
  // Header and kept rows go to a temporary file renamed over the old one, so a crash here never
  // loses the history; the run then appends.
  const std::string tmp = file.string() + ".tmp";
  std::FILE* t = std::fopen(tmp.c_str(), "w");
  if (!t) throw RunError(fmt::format("{}: cannot write", tmp));
  std::fprintf(t, "%s\n", header.c_str());
  for (const auto& l : kept) std::fprintf(t, "%s\n", l.c_str());
  if (std::ferror(t) | std::fclose(t)) {
    const std::string cause = std::strerror(errno);
    std::error_code rm;
    std::filesystem::remove(tmp, rm);
    throw RunError(fmt::format("{}: write failed: {}", tmp, cause));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec)
    throw RunError(fmt::format("{}: cannot rename to {}: {}", tmp, file.string(), ec.message()));
  f_ = std::fopen(file.c_str(), "a");
  if (!f_) throw RunError(fmt::format("{}: cannot append", file.string()));
}

Timeline::~Timeline() {
  if (f_) std::fclose(f_);
}

void Timeline::row(std::uint64_t step, double time, double dt, const Diagnostics& d, double wall_s,
                   double e_clamp, std::span<const double> extra) {
  if (extra.size() != extra_)
    throw std::logic_error(
        fmt::format("timeline: {} module values for {} columns", extra.size(), extra_));
  std::fprintf(f_, "%llu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.6f,%.17g,%.17g",
               static_cast<unsigned long long>(step), time, dt, d.e_kin, d.e_pot, d.e_therm,
               d.e_total(), d.momentum[0], d.momentum[1], d.momentum[2], wall_s, d.abs_momentum,
               e_clamp);
  for (double v : extra) std::fprintf(f_, ",%.17g", v);
  std::fputc('\n', f_);
}

void Timeline::flush() {
  if (std::fflush(f_) != 0 || std::ferror(f_))
    throw RunError(fmt::format("{}: write failed: {}", file_.string(), std::strerror(errno)));
}

}  // namespace multizoom::run
