// Counting heap allocations, for the tests that prove a hot path (a control
// step, a GP update, a reservoir step) never allocates.
//
// count_allocations.cpp interposes the C allocator (malloc and friends, which
// operator new and Eigen both end in) for the whole test binary that links
// it, forwarding to glibc's own __libc_* functions; so each binary links it at
// most once, and it works with glibc only.
#pragma once

#include <functional>

namespace myoctl::test {

// Number of heap allocations the calling thread makes while f() runs (those
// of other threads, such as a background rebuild's worker, are not counted).
long count_allocations(const std::function<void()>& f);

// The calling thread's heap allocations and frees (free of a non-null
// pointer) while f() runs: a hot path that frees a large block (an N×N
// factorisation) pays for it as much as for an allocation.
struct HeapCalls {
  long allocations = 0;
  long frees = 0;
};
HeapCalls count_heap_calls(const std::function<void()>& f);

}  // namespace myoctl::test
