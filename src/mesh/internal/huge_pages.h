// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/mesh: large arrays on transparent huge pages (core/huge_pages.h says why) and
// faulted in by every core.
#pragma once
#include <cstddef>
#include <vector>

#include "core/huge_pages.h"

namespace hatch3d::mesh::detail {

using core::advise_huge_pages;

// Input: a vector (best empty, so that its memory is fresh) and how many elements it is to
// hold. Output: capacity for at least n elements, advised as above. Call it before resize,
// assign or push_back; the contents do not change.
template <class T>
void reserve_on_huge_pages(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(static_cast<void*>(v.data()), v.capacity() * sizeof(T));
}

// Input: memory of this process. Output: its pages faulted in (zeroed by the kernel where fresh)
// by every core, a chunk each; the contents do not change. Nothing for ranges under 8 MiB.
void populate_pages(void* data, std::size_t bytes);

// reserve_on_huge_pages, then the capacity's pages faulted in by every core: for a vector about
// to be resized to n on one thread (whose first touches would otherwise all be that thread's).
// Only where n is what it will hold: the whole capacity becomes resident at once.
template <class T>
void reserve_faulted_in(std::vector<T>& v, std::size_t n) {
  reserve_on_huge_pages(v, n);
  populate_pages(static_cast<void*>(v.data()), v.capacity() * sizeof(T));
}

}  // namespace hatch3d::mesh::detail
