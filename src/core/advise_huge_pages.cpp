// SPDX-License-Identifier: GPL-3.0-or-later
// madvise works on whole pages: only the 2 MiB pages wholly inside the range are advised, so
// neighbouring allocations are never affected. Failure (no THP, an old kernel) changes nothing
// but speed, so it is ignored.
#include <sys/mman.h>

#include <cstdint>

#include "core/huge_pages.h"

namespace hatch3d::core {

void advise_huge_pages(void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (data == nullptr || end <= begin) return;
  ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace hatch3d::core
