//! One file per subcommand: its arguments and what it does.

pub mod bench;
pub mod compare;
pub mod generate;
pub mod metrics;
pub mod render;
