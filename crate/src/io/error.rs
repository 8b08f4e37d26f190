//! The one error every reader returns.

use std::fmt;

/// Why a file could not be read. Display gives one line: where, then what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LoadError {
    /// The text is not well formed (YAML syntax, or a MovingAI line that cannot be read).
    /// Lines and columns count from 1.
    Syntax {
        /// The line of the fault, from 1.
        line: usize,
        /// The column of the fault, from 1, when the parser knows it.
        column: Option<usize>,
        /// What the parser objected to.
        message: String,
    },
    /// Well-formed, but not the shape the format needs. `at` is a path into the document,
    /// `agents[1].start`; empty for the document as a whole.
    Shape {
        /// Where in the document, e.g. `agents[1].start`; empty for the whole document.
        at: String,
        /// What is wrong there.
        message: String,
    },
    /// Two documents that should go together do not (a two-stage pair, a `.map` and its
    /// `.scen`).
    Mismatch {
        /// What does not match, as a sentence.
        message: String,
    },
    /// An error inside one of several documents: `document` names it (a file name,
    /// `stage 2`, `scen`).
    In {
        /// Which document the error is in.
        document: String,
        /// The error found in it.
        error: Box<LoadError>,
    },
}

impl LoadError {
    /// A [`LoadError::Shape`] at the document path `at`.
    pub fn shape(at: impl Into<String>, message: impl Into<String>) -> Self {
        LoadError::Shape {
            at: at.into(),
            message: message.into(),
        }
    }

    /// A [`LoadError::Mismatch`] saying `message`.
    pub fn mismatch(message: impl Into<String>) -> Self {
        LoadError::Mismatch {
            message: message.into(),
        }
    }

    /// A [`LoadError::Syntax`] at `line` (and `column`), both counted from 1.
    pub fn syntax(line: usize, column: Option<usize>, message: impl Into<String>) -> Self {
        LoadError::Syntax {
            line,
            column,
            message: message.into(),
        }
    }

    /// The same error, said to be inside `document` (a file name, `stage 1`).
    pub fn in_document(self, document: impl Into<String>) -> Self {
        LoadError::In {
            document: document.into(),
            error: Box::new(self),
        }
    }

    /// A serde_yaml error as a syntax error at its line and column. serde_yaml's own text
    /// repeats the position (`... at line 3 column 5`); that copy is dropped so the position
    /// is said once, first.
    pub(crate) fn from_yaml(err: serde_yaml::Error) -> Self {
        let full = err.to_string();
        match err.location() {
            Some(loc) => {
                let repeated = format!(" at line {} column {}", loc.line(), loc.column());
                let message = full.replacen(&repeated, "", 1);
                LoadError::syntax(loc.line(), Some(loc.column()), message)
            }
            None => LoadError::shape("", full),
        }
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoadError::Syntax {
                line,
                column: Some(column),
                message,
            } => write!(f, "line {line}, column {column}: {message}"),
            LoadError::Syntax {
                line,
                column: None,
                message,
            } => write!(f, "line {line}: {message}"),
            LoadError::Shape { at, message } if at.is_empty() => f.write_str(message),
            LoadError::Shape { at, message } => write!(f, "{at}: {message}"),
            LoadError::Mismatch { message } => f.write_str(message),
            LoadError::In { document, error } => write!(f, "{document}: {error}"),
        }
    }
}

impl std::error::Error for LoadError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaml_syntax_errors_say_line_and_column_once() {
        let err = serde_yaml::from_str::<serde_yaml::Value>("a: [1, 2\nb: 3").unwrap_err();
        let text = LoadError::from_yaml(err).to_string();
        assert!(text.starts_with("line 2, column "), "{text}");
        assert_eq!(text.matches("line 2").count(), 1, "{text}");
    }

    #[test]
    fn nested_documents_are_named_outside_in() {
        let e = LoadError::shape("agents[0].goal", "expected [x, y] integers, found nothing")
            .in_document("stage 2")
            .in_document("env_2_stage.yaml");
        assert_eq!(
            e.to_string(),
            "env_2_stage.yaml: stage 2: agents[0].goal: expected [x, y] integers, found nothing"
        );
    }
}
