//! `UsageError`: input the tool must refuse (a bad flag value, an unknown key, a scene that
//! cannot run). It exits with code 2 and nothing is written.

use std::fmt;

/// Bad input from the user: names what was wrong, its value, what is accepted and the fix.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UsageError {
    /// The whole message, ready to print.
    pub message: String,
}

impl UsageError {
    /// A usage error from its four parts: the key or parameter, the value given, what is
    /// accepted and how to fix it.
    pub fn new(
        key: impl fmt::Display,
        value: impl fmt::Display,
        accepted: impl fmt::Display,
        fix: impl fmt::Display,
    ) -> Self {
        Self {
            message: format!("invalid `{key}` = {value}: accepted {accepted}; fix: {fix}"),
        }
    }

    /// A usage error with a free-form message.
    pub fn message(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

impl fmt::Display for UsageError {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        formatter.write_str(&self.message)
    }
}

impl std::error::Error for UsageError {}

impl From<sph_core::ConfigError> for UsageError {
    fn from(error: sph_core::ConfigError) -> Self {
        Self::message(error.to_string())
    }
}
