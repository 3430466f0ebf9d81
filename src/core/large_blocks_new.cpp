// SPDX-License-Identifier: GPL-3.0-or-later
// The programs' global operator new (replacing the standard library's, as [new.delete] allows):
// the same malloc, and blocks of 2 MiB and more advised onto transparent huge pages
// (core/huge_pages.h), so that their first touch is one fault per 2 MiB, not 512. The skins' ray
// index, the slicer's per-layer face lists, the stages' large vectors: at a million triangles the
// planning took 0.945 -> 0.91 s and the slicer's set-up 33 -> 24 ms on two CPUs, peak memory
// up by at most about 0.3 MB on the samples, the real models and the spheres. The standard operator delete
// (free) still releases every block; the array and nothrow forms of libstdc++ call this one.
// Linked into executables only (the object library hatch3d_large_blocks): a library must not
// choose its users' allocator.
#include <cstdlib>
#include <new>

#include "core/huge_pages.h"

void* operator new(std::size_t bytes) {
  constexpr std::size_t kLarge = std::size_t{2} << 20;
  for (;;) {
    if (void* p = std::malloc(bytes ? bytes : 1)) {
      if (bytes >= kLarge) hatch3d::core::advise_huge_pages(p, bytes);
      return p;
    }
    // As the standard one: the new handler may free memory and return, else it throws.
    std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}
