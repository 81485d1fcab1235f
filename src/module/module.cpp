#include "multizoom/module/module.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <variant>

#include "multizoom/core/error.hpp"
#include "multizoom/core/fields.hpp"

namespace multizoom::module {

void Frame::require_physical_units(const std::string& section) const {
  if (!units.physical)
    throw InputError(fmt::format(
        "{}: {}.enabled: needs physical units (units.length_in_cm, units.mass_in_g and "
        "units.velocity_in_cm_per_s), not units.G alone: cooling rates, temperatures and "
        "heating rates are in cgs",
        origin, section));
}

double Frame::a_of(double t) const {
  if (!background) return 1.0;
  return background->advance(a_begin, std::max(0.0, t - t_begin));
}

std::size_t World::add(const Particles& add) {
  if (add.size() == 0) return 0;
  append(p_, add);
  changed();
  return add.size();
}

void World::change_type(std::size_t i, std::uint8_t t) {
  p_.type[i] = t;
  for_each_field(p_, [&](auto& v, const Field& f) {
    if (!(f.types & type_bit(t))) v[i] = 0;
  });
  changed();
}

}  // namespace multizoom::module
