//! Workspace operations for collide (see the module of the same name).
