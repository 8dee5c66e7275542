//! Bad input in one place: the `.case` files of `cases/` (a command, its input and the exact
//! first line of its error), scenes that must render finite or be refused, hostile use of the
//! command line (special files, limits, signals) and of batch folders.

mod batch;
mod cases;
mod hostile_use;
mod renderer;
