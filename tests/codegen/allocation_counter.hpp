#pragma once
// Counts heap allocations between start() and stop(): allocation_counter.cpp replaces the global
// operator new (every form) and, outside AddressSanitizer builds (which own malloc), malloc,
// calloc, realloc and the aligned forms, forwarding to glibc's allocator.

namespace alloc_probe {

/// Begins counting (resets the count).
void start();
/// Ends counting; returns the number of allocations since start().
long stop();
/// Whether malloc itself is counted in this build (false under AddressSanitizer).
bool counts_malloc();

}  // namespace alloc_probe
