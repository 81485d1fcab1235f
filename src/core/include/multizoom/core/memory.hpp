#pragma once
/// Process-wide allocator settings for long runs (called once, at the start of main).
namespace multizoom {

/// Keeps freed large blocks in the heap for reuse instead of returning them to the system, so
/// that the arrays each step allocates (trees, per-particle work arrays) are not page-faulted and
/// zeroed by the kernel again at every step. glibc only; elsewhere it does nothing.
void keep_freed_memory();

}  // namespace multizoom
