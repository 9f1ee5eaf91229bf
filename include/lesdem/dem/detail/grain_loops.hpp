// SPDX-License-Identifier: MIT
// GrainLoops: the loops of one DEM pass over grains, on one thread for small scenes (an
// OpenMP team costs more than it saves there) or split statically across threads. Sums
// combine in thread order, so a result depends on the thread count, never on timing.
#pragma once
#include <algorithm>
#include <cstddef>
#include <string_view>
#include <utility>

#include "lesdem/core/parallel.hpp"

namespace lesdem::dem::detail {

struct GrainLoops {
  int threads = 1;  ///< 1: plain serial loops; > 1: lesdem::parallel_*

  /// k(i) for i in [b, e).
  template <class K>
  void for_each(std::string_view label, std::ptrdiff_t b, std::ptrdiff_t e, K&& k) const {
    if (threads == 1) {
      for (std::ptrdiff_t i = b; i < e; ++i) k(i);
    } else {
      lesdem::parallel_for(label, b, e, std::forward<K>(k));
    }
  }
  /// init + sum of k(i) over [b, e).
  template <class T, class K>
  T sum(std::string_view label, std::ptrdiff_t b, std::ptrdiff_t e, T init, K&& k) const {
    if (threads == 1) {
      T acc = init;
      for (std::ptrdiff_t i = b; i < e; ++i) acc += k(i);
      return acc;
    }
    return lesdem::parallel_reduce<T>(label, b, e, init, std::forward<K>(k));
  }
  /// combine(...combine(init, k(b))..., k(e - 1)) per thread block, blocks combined in order.
  template <class T, class K, class C>
  T reduce(std::string_view label, std::ptrdiff_t b, std::ptrdiff_t e, T init, K&& k, C combine) const {
    if (threads == 1) {
      T acc = init;
      for (std::ptrdiff_t i = b; i < e; ++i) acc = combine(acc, k(i));
      return acc;
    }
    return lesdem::parallel_reduce<T>(label, b, e, init, std::forward<K>(k), combine);
  }
  /// max(init, k(i) over [b, e)).
  template <class T, class K>
  T max(std::string_view label, std::ptrdiff_t b, std::ptrdiff_t e, T init, K&& k) const {
    if (threads == 1) {
      T acc = init;
      for (std::ptrdiff_t i = b; i < e; ++i) acc = std::max(acc, k(i));
      return acc;
    }
    return lesdem::parallel_max<T>(label, b, e, init, std::forward<K>(k));
  }
};

}  // namespace lesdem::dem::detail
