//! Workspace operations for bounds (see the module of the same name).
