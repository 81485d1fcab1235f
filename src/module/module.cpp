#include "multizoom/module/module.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <variant>

#include "multizoom/core/error.hpp"
#include "multizoom/core/fields.hpp"

namespace multizoom::module {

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
