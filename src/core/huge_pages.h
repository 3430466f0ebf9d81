// SPDX-License-Identifier: GPL-3.0-or-later
// Large arrays on transparent huge pages. The first touch of every fresh 4 KiB page is a page
// fault, and on the 2-CPU VM the benchmarks run on one costs about 9 us: a 48 MB array took
// 0.11 s to fill the first time, 0.003 s on 2 MiB pages (an 18 MB one 40 ms, 1.4 ms).
#pragma once
#include <cstddef>
#include <vector>

namespace hatch3d::core {

// Input: memory of this process not yet touched (or touched: then nothing changes for it).
// Output: the whole 2 MiB pages inside [data, data + bytes) advised MADV_HUGEPAGE; nothing
// when the kernel has no transparent huge pages or the range holds no whole huge page.
void advise_huge_pages(void* data, std::size_t bytes);

// Input: a vector (best empty, so that its memory is fresh) and how many elements it is to
// hold. Output: capacity for at least n elements, advised as above. Call it before resize,
// assign or push_back; the contents do not change.
template <class T>
void reserve_on_huge_pages(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(static_cast<void*>(v.data()), v.capacity() * sizeof(T));
}

// Input: memory of this process. Output: its pages faulted in (zeroed by the kernel where fresh)
// by every core, 2 MiB each; the contents do not change. Nothing for ranges of 2 MiB or less.
void populate_pages(void* data, std::size_t bytes);

// reserve_on_huge_pages, then the capacity's pages faulted in by every core: for a vector about
// to be resized to n on one thread (whose first touches would otherwise all be that thread's).
// Only where n is what it will hold: the whole capacity becomes resident at once.
template <class T>
void reserve_faulted_in(std::vector<T>& v, std::size_t n) {
  reserve_on_huge_pages(v, n);
  populate_pages(static_cast<void*>(v.data()), v.capacity() * sizeof(T));
}

}  // namespace hatch3d::core
