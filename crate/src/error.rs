//! The one error type of the core. `bindings` maps it to a JS `Error` once, with its [`ErrorCode`]
//! as `code` (and `line` where the input has one), so JavaScript switches on the code and never
//! on the message; the CLI prints its `Display` as a single line, so every message must read well
//! on its own.

use serde::{Deserialize, Serialize};
use std::fmt;
use tsify_next::Tsify;

/// What kind of failure an [`Error`] is: the `code` of the JS error. The worker adds `crashed`
/// (the core trapped and was rebuilt) and the client `timeout` and `worker-dead`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "kebab-case")]
#[tsify(missing_as_null)]
pub enum ErrorCode {
    /// The input file is not what it claims (a line that does not parse, no faces, binary data).
    BadInput,
    /// Arguments outside what an operation accepts.
    InvalidArgument,
    /// A model id the workspace does not hold (never made, deleted, or purged).
    UnknownModel,
    /// The caller cancelled; nothing was changed.
    Cancelled,
    /// Input or work beyond one of `schema::LIMITS`.
    Limit,
    /// A failure of the core itself.
    Internal,
}

impl ErrorCode {
    /// The code as JavaScript sees it (`"bad-input"`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            ErrorCode::BadInput => "bad-input",
            ErrorCode::InvalidArgument => "invalid-argument",
            ErrorCode::UnknownModel => "unknown-model",
            ErrorCode::Cancelled => "cancelled",
            ErrorCode::Limit => "limit",
            ErrorCode::Internal => "internal",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A problem tied to a line of the input (1-based, the first physical line of a
    /// `\`-continued logical line).
    Line { line: usize, message: String },
    /// Input that parsed but holds no surface to work on.
    NoFaces { detail: String },
    /// Input that is not an OBJ text at all.
    NotText { offset: usize },
    /// A failure inside tobj that the pre-pass did not foresee; tobj gives no line number.
    Obj(String),
    /// A problem in a binary file (STL, PLY, GLB, 3MF), at a byte offset of the file.
    At { offset: usize, message: String },
    /// A file of a known format that could not be read, where no line or offset applies (a
    /// glTF whose JSON names a missing buffer, a 3MF without a model part).
    Format { format: &'static str, message: String },
    /// A mesh id the workspace does not hold (removed, or never loaded).
    UnknownMesh(u32),
    /// Geometry that violates a mesh invariant (index out of range, non-finite coordinate).
    InvalidMesh(String),
    /// The caller cancelled a long call; nothing was changed.
    Cancelled,
    /// Arguments outside what an operation accepts (a target of 0 triangles, a bad level).
    InvalidArgument(String),
    /// Input or work past one of `schema::LIMITS` (file size, triangles, samples).
    Limit(String),
    /// The core broke one of its own rules (a bug, not the caller's mistake).
    Internal(String),
}

impl Error {
    pub fn at(line: usize, message: impl Into<String>) -> Self {
        Error::Line { line, message: message.into() }
    }

    pub fn code(&self) -> ErrorCode {
        match self {
            Error::Line { .. }
            | Error::NoFaces { .. }
            | Error::NotText { .. }
            | Error::Obj(_)
            | Error::At { .. }
            | Error::Format { .. }
            | Error::InvalidMesh(_) => ErrorCode::BadInput,
            Error::UnknownMesh(_) => ErrorCode::UnknownModel,
            Error::Cancelled => ErrorCode::Cancelled,
            Error::InvalidArgument(_) => ErrorCode::InvalidArgument,
            Error::Limit(_) => ErrorCode::Limit,
            Error::Internal(_) => ErrorCode::Internal,
        }
    }

    pub fn at_offset(offset: usize, message: impl Into<String>) -> Self {
        Error::At { offset, message: message.into() }
    }

    /// The byte offset of the input the error refers to, when there is one.
    pub fn offset(&self) -> Option<usize> {
        match self {
            Error::At { offset, .. } | Error::NotText { offset } => Some(*offset),
            _ => None,
        }
    }

    /// The input line the error refers to, when there is one.
    pub fn line(&self) -> Option<usize> {
        match self {
            Error::Line { line, .. } => Some(*line),
            _ => None,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Line { line, message } => write!(f, "line {line}: {message}"),
            Error::NoFaces { detail } => write!(f, "no faces: {detail}"),
            Error::NotText { offset } => {
                write!(f, "not a text OBJ file: binary data (a zero byte) at byte offset {offset}")
            }
            Error::Obj(message) => write!(f, "OBJ could not be read: {message}"),
            Error::At { offset, message } => write!(f, "byte offset {offset}: {message}"),
            Error::Format { format, message } => write!(f, "{format}: {message}"),
            Error::UnknownMesh(id) => write!(f, "no mesh with id {id}"),
            Error::InvalidMesh(message) => write!(f, "invalid mesh: {message}"),
            Error::Cancelled => write!(f, "cancelled"),
            Error::InvalidArgument(message) | Error::Limit(message) => write!(f, "{message}"),
            Error::Internal(message) => write!(f, "internal error: {message}"),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_error_has_its_code_and_the_code_its_name() {
        let cases = [
            (Error::at(3, "bad"), ErrorCode::BadInput),
            (Error::NoFaces { detail: "x".into() }, ErrorCode::BadInput),
            (Error::NotText { offset: 0 }, ErrorCode::BadInput),
            (Error::Obj("x".into()), ErrorCode::BadInput),
            (Error::InvalidMesh("x".into()), ErrorCode::BadInput),
            (Error::UnknownMesh(4), ErrorCode::UnknownModel),
            (Error::Cancelled, ErrorCode::Cancelled),
            (Error::InvalidArgument("x".into()), ErrorCode::InvalidArgument),
            (Error::Limit("x".into()), ErrorCode::Limit),
            (Error::Internal("x".into()), ErrorCode::Internal),
        ];
        for (e, code) in cases {
            assert_eq!(e.code(), code, "{e}");
            let json = serde_json::to_string(&code).unwrap();
            assert_eq!(json, format!("\"{}\"", code.as_str()));
        }
        assert_eq!(Error::at(3, "bad").line(), Some(3));
        assert_eq!(Error::Cancelled.line(), None);
    }
}
