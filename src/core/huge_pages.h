// SPDX-License-Identifier: GPL-3.0-or-later
// Large arrays on transparent huge pages. The first touch of every fresh 4 KiB page is a page
// fault, and on the 2-CPU VM the benchmarks run on one costs about 9 us: a 48 MB array took
// 0.11 s to fill the first time, 0.003 s on 2 MiB pages (an 18 MB one 40 ms, 1.4 ms).
#pragma once
#include <cstddef>

namespace hatch3d::core {

// Input: memory of this process not yet touched (or touched: then nothing changes for it).
// Output: the whole 2 MiB pages inside [data, data + bytes) advised MADV_HUGEPAGE; nothing
// when the kernel has no transparent huge pages or the range holds no whole huge page.
void advise_huge_pages(void* data, std::size_t bytes);

}  // namespace hatch3d::core
