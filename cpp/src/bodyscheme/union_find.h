// Disjoint sets of body parts (internal to the bodyscheme area): the
// spanning-tree search and the sampling of new local models across the
// components the valid models leave apart.
#pragma once

#include <numeric>
#include <vector>

namespace myoctl::bodyscheme::detail {

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(static_cast<std::size_t>(n)) { std::iota(parent_.begin(), parent_.end(), 0); }

  // The representative of i's set (path halving).
  int find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  // Joins the sets of a and b; false if they were one set already.
  bool unite(int a, int b) {
    const int ra = find(a), rb = find(b);
    if (ra == rb) return false;
    parent_[ra] = rb;
    return true;
  }

 private:
  std::vector<int> parent_;
};

}  // namespace myoctl::bodyscheme::detail
