//! What a subcommand reads from standard input, bounded and checked before anything is done
//! with it (the arguments are clap's).

use std::io::Read;

/// The most a command reads from standard input (64 MiB: a JSON file of a million cases is
/// a tenth of that). More is refused by name, before it is held in memory.
pub const MAX_STDIN_BYTES: u64 = 64 << 20;

/// Standard input as text, at most [`MAX_STDIN_BYTES`].
pub fn stdin() -> Result<String, String> {
    let mut s = String::new();
    std::io::stdin().take(MAX_STDIN_BYTES + 1).read_to_string(&mut s).map_err(|e| format!("reading stdin: {e}"))?;
    if s.len() as u64 > MAX_STDIN_BYTES {
        return Err(format!("stdin holds more than {} MiB; at most that much is read", MAX_STDIN_BYTES >> 20));
    }
    Ok(s)
}
