//! Hash-consed expression DAG over exact rationals.
