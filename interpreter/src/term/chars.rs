//! Character classes that the reader, the writer, `char_type/2` and
//! `portray_clause/1` must agree on.
//!
//! Each of them used to carry its own list of symbol characters, and the
//! lists disagreed beyond ASCII (the reader glued format characters such as
//! U+200B into symbol atoms that the writer then quoted, and the listing
//! knew only ASCII), so an atom could be read as one thing and written or
//! classified as another. One definition here keeps them the same.

/// Unicode format characters (category Cf) that text may hold invisibly:
/// never part of an unquoted atom, always escaped when written quoted.
pub fn is_format_char(c: char) -> bool {
    matches!(c as u32,
        0x200b..=0x200f | 0x202a..=0x202e | 0x2060..=0x2064 | 0x2066..=0x206f
        | 0xfeff | 0xfff9..=0xfffb)
}

/// A symbol character: the ASCII ones of ISO 6.4.2 (`#$&*+-./:<=>?@\^~`)
/// plus, beyond Latin-1's letters, the Unicode symbols and punctuation
/// SWI-Prolog also glues into symbol atoms (`∀`, `→`, `😀`).
pub fn is_symbol_char(c: char) -> bool {
    match c {
        '#' | '$' | '&' | '*' | '+' | '-' | '.' | '/' | ':' | '<' | '=' | '>' | '?' | '@'
        | '\\' | '^' | '~' => true,
        _ if (c as u32) < 0xa1 => false,
        _ => !c.is_alphanumeric() && !c.is_whitespace() && !c.is_control() && !is_format_char(c),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symbol_chars() {
        for c in "#$&*+-./:<=>?@\\^~∀→😀".chars() {
            assert!(is_symbol_char(c), "{c:?}");
        }
        for c in "az_AZ09 \t\n'\"(),;|!%\u{a0}\u{200b}\u{feff}é".chars() {
            assert!(!is_symbol_char(c), "{c:?}");
        }
    }
}
