//! Workspace operations for simplify (see the module of the same name).
