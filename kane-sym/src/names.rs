//! The names a model may have.

use crate::error::{KaneError, Result};

/// Check a model name: the one name rule, and not a Rust keyword (it names a module and a file).
pub(crate) fn check_model_name(name: &str) -> Result<()> {
    if !kane_codegen::is_valid_name(name) || kane_codegen::is_keyword(name) {
        return Err(KaneError::BadName { name: name.into(), what: "model (not a Rust keyword)" });
    }
    Ok(())
}
