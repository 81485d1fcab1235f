#include "multizoom/module/neighbours.hpp"

#include <algorithm>

#include "multizoom/module/frame.hpp"

namespace multizoom::module {

namespace {
constexpr int kLeafSize = 32;  // members per leaf: range queries of tens of neighbours
}

NeighbourIndex::NeighbourIndex(const Particles& p, std::vector<std::size_t> members,
                               const Periodicity& per)
    : members_(std::move(members)), per_(per) {
  const std::size_t n = members_.size();
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  m_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    x_[k] = p.x[members_[k]];
    y_[k] = p.y[members_[k]];
    z_[k] = p.z[members_[k]];
    m_[k] = p.mass[members_[k]];
  }
  if (n == 0) return;
  std::array<double, 3> lo{};
  double size = 0;
  if (per.box[0] > 0 && per.box[1] > 0 && per.box[2] > 0)
    size = std::max({per.box[0], per.box[1], per.box[2]});
  else
    bounding_cube(x_.data(), y_.data(), z_.data(), n, lo, size);
  build_octree(tree_, x_.data(), y_.data(), z_.data(), m_.data(), n, lo, size, kLeafSize, false);
}

Neighbours::Neighbours(const Frame& frame) : frame_(frame) {}

const NeighbourIndex& Neighbours::get(
    const std::string& name, const Particles& p,
    const std::function<std::vector<std::size_t>(const Particles&)>& select) {
  auto it = built_.find(name);
  if (it == built_.end()) {
    Periodicity per;
    if (frame_.periodic) per.box = frame_.box;
    it = built_.emplace(name, std::make_unique<NeighbourIndex>(p, select(p), per)).first;
  }
  return *it->second;
}

}  // namespace multizoom::module
