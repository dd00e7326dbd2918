//! The one error type of the core. `wasm.rs` maps it to a JS `Error` once; the CLI prints its
//! `Display` as a single line, so every message must read well on its own.

use std::fmt;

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
}

impl Error {
    pub fn at(line: usize, message: impl Into<String>) -> Self {
        Error::Line { line, message: message.into() }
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
            Error::InvalidArgument(message) => write!(f, "{message}"),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;
