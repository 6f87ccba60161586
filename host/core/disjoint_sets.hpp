#pragma once
// Union-find over the integers 0..n-1, for grouping faces into components or fans.

#include <numeric>
#include <vector>

namespace patchseg {

class DisjointSets {
 public:
  explicit DisjointSets(int count) : parent_(count) { std::iota(parent_.begin(), parent_.end(), 0); }

  // The representative of i's set (path halving).
  int find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  // Merges the sets of a and b; the smaller representative is kept, so the
  // result does not depend on the order of the merges.
  void unite(int a, int b) {
    const int ra = find(a), rb = find(b);
    if (ra < rb)
      parent_[rb] = ra;
    else if (rb < ra)
      parent_[ra] = rb;
  }
  bool is_root(int i) const { return parent_[i] == i; }

 private:
  std::vector<int> parent_;
};

}  // namespace patchseg
