// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/mesh: relaxed atomic access to elements of plain arrays, for the parallel
// steps that count, claim or link entries of one vector from several threads. The project is
// C++17 (no std::atomic_ref); these are the GCC/Clang builtins std::atomic_ref is built on.
// Relaxed suffices: the values are only counts and indices, and tbb's parallel_for ends with
// the synchronisation that makes every write visible to what follows.
#pragma once

namespace hatch3d::mesh::detail {

template <class T>
T atomic_load(const T& x) {
  return __atomic_load_n(&x, __ATOMIC_RELAXED);
}

template <class T>
void atomic_store(T& x, T value) {
  __atomic_store_n(&x, value, __ATOMIC_RELAXED);
}

// Returns the value before the addition.
template <class T>
T atomic_fetch_add(T& x, T value) {
  return __atomic_fetch_add(&x, value, __ATOMIC_RELAXED);
}

// Replaces x by `desired` if it equals `expected`; else `expected` receives x.
template <class T>
bool atomic_compare_exchange(T& x, T& expected, T desired) {
  return __atomic_compare_exchange_n(&x, &expected, desired, false, __ATOMIC_RELAXED, __ATOMIC_RELAXED);
}

}  // namespace hatch3d::mesh::detail
