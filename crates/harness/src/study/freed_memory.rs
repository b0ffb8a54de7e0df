//! Handing the memory that forgotten caches freed back to the operating system.
//!
//! glibc's allocator keeps freed heap pages mapped: after the runner forgets a study's caches, the
//! process's resident set stays near its high-water mark (issue 27 measured 796 MiB held after
//! `scaling` with every cache empty, not explained by per-thread arenas). `malloc_trim(0)`
//! returns every whole free page of the heap to the kernel. It changes no value the program
//! computes, only how much memory it holds; elsewhere than glibc it is a no-op.

/// Returns the heap's free pages to the operating system (glibc's `malloc_trim`; a no-op on
/// other allocators).
pub(crate) fn return_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        unsafe extern "C" {
            fn malloc_trim(pad: usize) -> i32;
        }
        // SAFETY: malloc_trim only releases free memory of glibc's own heap; it takes no pointer
        // and is safe to call at any time from any thread.
        unsafe {
            malloc_trim(0);
        }
    }
}
