// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_INTERNAL_UNION_FIND_H
#define CGAL_WHISKER_WEAVING_INTERNAL_UNION_FIND_H

// Disjoint sets of 0..n-1 with path halving; a union makes the smaller root
// the root, so the classes' representatives do not depend on the order of
// the unions (the surface validation's fans and components, the solids'
// containment, the §5 resolution's corner classes, the pillow's fans).

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

class Union_find {
 public:
  explicit Union_find(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::size_t(0)); }
  std::size_t find(std::size_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[(std::max)(a, b)] = (std::min)(a, b);
  }

 private:
  std::vector<std::size_t> parent_;
};

}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
