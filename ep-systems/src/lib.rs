//! Physical systems for ep, and the logic of the `ep` command-line program.
