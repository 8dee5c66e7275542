//! What a run of the process is given: stop requests, progress reports, memory limits, and
//! the temporaries to remove if it is ended.

pub mod cancel;
pub mod memory;
pub mod progress;
pub mod temporaries;
