//! Checks of the workspace as a whole: its dependency tree, the import structure of its
//! source files, and the macro's compile errors (the trybuild cases in `tests/ui/`).

mod dependencies;
mod module_imports;
mod ui;
