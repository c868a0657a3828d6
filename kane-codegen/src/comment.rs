//! Text from a model's inputs in the comments of generated code.
//!
//! A model's title, its frames' names (URDF link names), the command line that generated it
//! and the docs built from them come from files kane does not trust. Generated Rust holds
//! such text in three places only: string literals (`FRAMES`, `NAME`), which `quote` escapes
//! for us; identifiers, which are the user's valid names ([`crate::is_valid_name`]) bound by
//! [`crate::names`]; and comments (the banner's `//` lines and `///` docs), which is what
//! this module makes safe. A comment cannot be left by a character of its text when that text
//! holds no line break, so every character that could end a line or hide what a reader sees
//! is written as its escape `\u{..}` instead:
//! - every control character (`\n`, `\r`, `\t`, NEL and the rest of Unicode's `Cc`), so a
//!   `//` line and a `///` doc stay one line (prettyplease prints a doc holding a line break
//!   as a `/** */` block, which a `*/` in the text would close);
//! - the line and paragraph separators U+2028 and U+2029;
//! - the bidirectional controls of the "Trojan Source" class (U+061C, U+200E, U+200F,
//!   U+202A..=U+202E, U+2066..=U+2069), which make the code a reader sees differ from the
//!   code the compiler reads, and which rustc refuses in comments;
//! - the byte-order mark U+FEFF and the zero-width characters U+200B..=U+200D and U+2060.
//!
//! Invariant: no character for which [`is_unsafe`] holds reaches a generated module other
//! than the `\n` that ends its lines; `emit` checks the whole file before returning it.

use std::borrow::Cow;

/// Whether `c` may not stand as itself in a comment of generated code (the module's
/// documentation lists them).
pub fn is_unsafe(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{061c}'
                | '\u{200b}'..='\u{200f}'
                | '\u{2028}'..='\u{202e}'
                | '\u{2060}'
                | '\u{2066}'..='\u{2069}'
                | '\u{feff}'
        )
}

/// `text` as one line of a comment: every [`is_unsafe`] character as its escape `\u{..}`.
///
/// ```
/// use kane_codegen::comment_text;
/// assert_eq!(comment_text("panda"), "panda");
/// assert_eq!(comment_text("a\npub fn evil() {}"), "a\\u{a}pub fn evil() {}");
/// assert_eq!(comment_text("x\u{202e}y"), "x\\u{202e}y");
/// ```
pub fn comment_text(text: &str) -> Cow<'_, str> {
    if !text.chars().any(is_unsafe) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if is_unsafe(c) {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// The first character of `source` that breaks the invariant (an unsafe character other than
/// `\n`), with its line number, if any.
pub(crate) fn first_unsafe(source: &str) -> Option<(usize, char)> {
    source.split('\n').enumerate().find_map(|(k, line)| line.chars().find(|&c| is_unsafe(c)).map(|c| (k + 1, c)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_class_is_escaped_and_nothing_else() {
        let hostile =
            "t\tn\nr\rnel\u{85}ls\u{2028}ps\u{2029}rlo\u{202e}lri\u{2066}pdi\u{2069}alm\u{61c}bom\u{feff}zw\u{200b}";
        let safe = comment_text(hostile);
        assert!(!safe.chars().any(is_unsafe), "{safe}");
        for escape in ["\\u{9}", "\\u{a}", "\\u{d}", "\\u{85}", "\\u{2028}", "\\u{202e}", "\\u{2066}", "\\u{feff}"] {
            assert!(safe.contains(escape), "{escape} missing from {safe}");
        }
        // Ordinary text, quotes, backslashes, comment markers and non-ASCII letters stay as
        // they are: inside a one-line comment they are only text.
        let plain = "Ünïcode \"q\" \\ */ /* // é 机器人";
        assert_eq!(comment_text(plain), plain);
    }

    #[test]
    fn the_scan_finds_what_the_escape_removes() {
        assert_eq!(first_unsafe("a\nb\u{202e}"), Some((2, '\u{202e}')));
        assert_eq!(first_unsafe("fine\nlines\n"), None);
        // A carriage return before the line feed is found too (`str::lines` would drop it).
        assert_eq!(first_unsafe("cr\r\n"), Some((1, '\r')));
    }
}
