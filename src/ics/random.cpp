#include "multizoom/ics/random.hpp"

namespace multizoom::ics {

double Random::uniform() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double Random::uniform_open() {
  double u = 0;
  while (u == 0.0) u = uniform();
  return u;
}

}  // namespace multizoom::ics
