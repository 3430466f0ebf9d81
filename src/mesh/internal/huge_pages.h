// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/mesh: the loader's large arrays on transparent huge pages and faulted in by
// every core (core/huge_pages.h).
#pragma once
#include "core/huge_pages.h"

namespace hatch3d::mesh::detail {

using core::advise_huge_pages;
using core::populate_pages;
using core::reserve_faulted_in;
using core::reserve_on_huge_pages;

}  // namespace hatch3d::mesh::detail
