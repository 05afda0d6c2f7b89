// Counts heap allocations made anywhere in the process (the runtime included), for `standee-cli
// bench` and for the tests that check that per-frame work allocates nothing: allocation_counter.cpp
// replaces the global operator new / delete and, in builds without AddressSanitizer, interposes
// malloc, calloc, realloc and the aligned allocators (forwarding to glibc), so Eigen's allocations
// are counted too. Linked (the standee_allocation_counter object library) into standee-cli and
// those tests only.
#pragma once

namespace standee::cli {

/// Allocation calls (operator new of every form, malloc, calloc, realloc, aligned allocations) so
/// far in this process, on all threads.
long long allocationCount();
/// Whether malloc and friends are counted (false in AddressSanitizer builds, which own malloc; then
/// only operator new is).
bool countsMalloc();
/// Allocates through operator new, malloc and an Eigen vector and checks that each is counted:
/// a counter that misses allocations would report a false 0.
bool allocationCounterWorks();

}  // namespace standee::cli
