// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/mesh: a parallel sort of items that fall into many small buckets (an edge by
// its lower vertex, a triangle by its smallest corner, a corner by its vertex): a counting
// sort by bucket, then a sort of each bucket. The items are cut into a few slices, each
// counted and scattered by one task into places of its own (no atomics); the sort of each
// bucket by a strict total order makes the result the one sorted order, whatever the number
// of threads and their timing.
#pragma once
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "huge_pages.h"

namespace hatch3d::mesh::detail {

// Input: `count` items, item(i) for i in [0, count), count < 2^32; bucket(item) in [0, buckets);
// `less` a strict total order on the items that agrees with the buckets (bucket(a) < bucket(b)
// implies less(a, b)). Output: the items sorted by `less`; `begin` (if given) receives
// buckets + 1 offsets: bucket b is [begin[b], begin[b + 1]).
template <class Item, class MakeItem, class BucketOf, class Less>
std::vector<Item> bucket_sort(std::size_t count, std::size_t buckets, MakeItem item, BucketOf bucket, Less less,
                              std::vector<std::uint32_t>* begin = nullptr) {
  // A slice's counts take `buckets` entries: a few slices keep two cores busy without
  // multiplying that memory.
  const std::size_t slices = std::clamp<std::size_t>(std::min<std::size_t>(tbb::this_task_arena::max_concurrency(), 8),
                                                     1, std::max<std::size_t>(1, count >> 16));
  auto slice_begin = [count, slices](std::size_t s) { return count * s / slices; };
  // at[s * buckets + b]: first slice s's number of items in bucket b, then where they go.
  std::vector<std::uint32_t> at;
  reserve_faulted_in(at, slices * buckets);
  at.resize(slices * buckets, 0);
  tbb::parallel_for(std::size_t{0}, slices, [&](std::size_t s) {
    std::uint32_t* counts = at.data() + s * buckets;
    for (std::size_t i = slice_begin(s); i < slice_begin(s + 1); ++i) ++counts[bucket(item(i))];
  });
  std::vector<std::uint32_t> starts;
  reserve_on_huge_pages(starts, buckets + 1);
  starts.resize(buckets + 1);
  std::uint32_t place = 0;
  for (std::size_t b = 0; b < buckets; ++b) {
    starts[b] = place;
    for (std::size_t s = 0; s < slices; ++s) {
      const std::uint32_t n = at[s * buckets + b];
      at[s * buckets + b] = place;
      place += n;
    }
  }
  starts[buckets] = place;
  std::vector<Item> out;
  reserve_faulted_in(out, count);
  out.resize(count);
  tbb::parallel_for(std::size_t{0}, slices, [&](std::size_t s) {
    std::uint32_t* next = at.data() + s * buckets;
    for (std::size_t i = slice_begin(s); i < slice_begin(s + 1); ++i) {
      const Item it = item(i);
      out[next[bucket(it)]++] = it;
    }
  });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, buckets, 1 << 12), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t b = r.begin(); b < r.end(); ++b) {
      if (starts[b + 1] - starts[b] > 1) std::sort(out.begin() + starts[b], out.begin() + starts[b + 1], less);
    }
  });
  if (begin) *begin = std::move(starts);
  return out;
}

// Input: triangles. Output: one more than their highest vertex index (0 for none): the
// number of buckets of a sort by vertex.
inline std::size_t vertex_bound(const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  if (triangles.empty()) return 0;
  return std::size_t{1} + tbb::parallel_reduce(
                              tbb::blocked_range<std::size_t>(0, triangles.size(), 1 << 14), std::uint32_t{0},
                              [&triangles](const tbb::blocked_range<std::size_t>& r, std::uint32_t m) {
                                for (std::size_t t = r.begin(); t < r.end(); ++t) {
                                  m = std::max({m, triangles[t][0], triangles[t][1], triangles[t][2]});
                                }
                                return m;
                              },
                              [](std::uint32_t a, std::uint32_t b) { return std::max(a, b); });
}

}  // namespace hatch3d::mesh::detail
