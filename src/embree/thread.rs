//! Per-thread floating-point setup for tracing threads.

use super::sys;

/// Sets flush-to-zero and denormals-are-zero on the calling thread, as Embree recommends.
pub fn enable_flush_to_zero() {
    // SAFETY: only changes this thread's MXCSR rounding of denormals, which veach's
    // numerics do not rely on; it touches no memory.
    unsafe { sys::veach_enable_flush_to_zero() };
}

/// A rayon pool of `threads` threads (0: one per core), each with flush-to-zero set.
pub fn tracing_thread_pool(threads: usize) -> Result<rayon::ThreadPool, rayon::ThreadPoolBuildError> {
    rayon::ThreadPoolBuilder::new().num_threads(threads).start_handler(|_| enable_flush_to_zero()).build()
}
