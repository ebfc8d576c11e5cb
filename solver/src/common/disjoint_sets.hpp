#pragma once
// Union-find over 0 .. n-1 with path halving, each set's root its smallest element: what the
// connectivity searches (particle pairs, lattice runs) and the aggregation's block pieces join.
//
//   DisjointSets<std::int32_t> sets(n);   // n singletons
//   sets.unite(a, b);
//   bool joined = sets.find(a) == sets.find(b);
#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace poresph::detail {

template <class Index = std::size_t>
class DisjointSets {
 public:
  DisjointSets() = default;
  explicit DisjointSets(std::size_t n) { reset(n); }
  /// n singletons, reusing the storage.
  void reset(std::size_t n) {
    parent_.resize(n);
    std::iota(parent_.begin(), parent_.end(), Index(0));
  }
  Index find(Index i) {
    while (parent_[std::size_t(i)] != i) i = parent_[std::size_t(i)] = parent_[std::size_t(parent_[std::size_t(i)])];
    return i;
  }
  /// find without halving the path: for threads that only read while others read too.
  Index root(Index i) const {
    while (parent_[std::size_t(i)] != i) i = parent_[std::size_t(i)];
    return i;
  }
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::size_t(std::max(a, b))] = std::min(a, b);
  }

 private:
  std::vector<Index> parent_;
};

}  // namespace poresph::detail
