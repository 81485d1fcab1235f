#pragma once
/// The neighbour-search service: an octree over a selection of particles, built at most once per
/// step for each named set (feedback and mass loss gather gas around stars, sticky particles need
/// cold pairs, groups need all particles), with the minimum-image range query of the SPH search.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "multizoom/core/particles.hpp"
#include "multizoom/octree/neighbours.hpp"
#include "multizoom/octree/octree.hpp"

namespace multizoom::module {

struct Frame;

/// An octree over the particles `members` of a set.
class NeighbourIndex {
 public:
  /// Builds over p's particles `members` (indices into p) in the frame's box.
  NeighbourIndex(const Particles& p, std::vector<std::size_t> members, const Periodicity& per);
  /// Calls visit(i, r2) for every member i (index into the set) with squared distance r2 <
  /// radius^2 from (x, y, z) (minimum image in periodic boxes); `stack` is the caller's scratch
  /// (one per thread, reused: no allocation once warm). Returns the count.
  template <class Visit>
  std::size_t for_each_within(double x, double y, double z, double radius,
                              std::vector<std::uint32_t>& stack, Visit&& visit) const {
    if (members_.empty()) return 0;
    return multizoom::for_each_within(
        tree_, per_, x, y, z, radius, stack,
        [&](std::size_t j, double r2) { visit(members_[tree_.index[j]], r2); });
  }
  /// The members (indices into the set).
  const std::vector<std::size_t>& members() const { return members_; }

 private:
  std::vector<std::size_t> members_;
  std::vector<double> x_, y_, z_, m_;
  Octree tree_;
  Periodicity per_;
};

/// Neighbour indices by set name, valid for one step.
class Neighbours {
 public:
  /// Empty, over the frame's box.
  explicit Neighbours(const Frame& frame);
  /// The index of set `name` (built on first request in this step from the members `select`
  /// returns).
  const NeighbourIndex& get(
      const std::string& name, const Particles& p,
      const std::function<std::vector<std::size_t>(const Particles&)>& select);
  /// Drops every index (a new step, or the set changed).
  void clear() { built_.clear(); }

 private:
  const Frame& frame_;
  std::map<std::string, std::unique_ptr<NeighbourIndex>> built_;
};

}  // namespace multizoom::module
