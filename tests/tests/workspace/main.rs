//! Checks of the workspace as a whole: its dependency tree and the import structure of its
//! source files. (The macro's compile errors, the trybuild cases, are the `ep-ui-tests` package
//! in `tests/ui/`.)

mod dependencies;
mod module_imports;
