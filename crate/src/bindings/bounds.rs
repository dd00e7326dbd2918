//! JS binding for the bounds operations of the Workspace: type conversion only.
