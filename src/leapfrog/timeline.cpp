#include "multizoom/leapfrog/timeline.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "multizoom/core/error.hpp"

namespace multizoom::leapfrog {

namespace {
constexpr const char* kHeader =
    "step,time,dt,E_kin,E_pot,E_therm,E_total,p_x,p_y,p_z,wall_s,sum_m_abs_v\n";
}

Timeline::Timeline(const std::filesystem::path& file, long long restart_step) {
  std::vector<std::string> kept;
  if (restart_step >= 0) {
    std::ifstream in(file);
    std::string line;
    bool first = true;
    while (std::getline(in, line)) {
      if (first) {
        first = false;
        continue;  // header
      }
      if (line.empty()) continue;
      const long long step = std::stoll(line.substr(0, line.find(',')));
      if (step <= restart_step) kept.push_back(line);
    }
  }
  f_ = std::fopen(file.c_str(), "w");
  if (!f_) throw RunError(fmt::format("{}: cannot write", file.string()));
  std::fputs(kHeader, f_);
  for (const auto& l : kept) std::fprintf(f_, "%s\n", l.c_str());
}

Timeline::~Timeline() {
  if (f_) std::fclose(f_);
}

void Timeline::row(std::uint64_t step, double time, double dt, const Diagnostics& d, double wall_s) {
  std::fprintf(f_, "%llu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.6f,%.17g\n",
               static_cast<unsigned long long>(step), time, dt, d.e_kin, d.e_pot, d.e_therm,
               d.e_total(), d.momentum[0], d.momentum[1], d.momentum[2], wall_s, d.abs_momentum);
}

void Timeline::flush() { std::fflush(f_); }

}  // namespace multizoom::leapfrog
