//! JS binding for the simplify operations of the Workspace: type conversion only.
