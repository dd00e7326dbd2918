//! JS binding for the collide operations of the Workspace: type conversion only.
