//! Scalars written so that both serde_yaml (YAML 1.2) and the lab's PyYAML (YAML 1.1) read
//! them back as the same value and type.

use crate::grid::Cell;
use crate::scenario::AgentName;

/// Words PyYAML reads as booleans or null when unquoted.
const YAML11_RESERVED: &[&str] = &[
    "y", "n", "yes", "no", "on", "off", "true", "false", "null", "~",
];

/// An agent name: integers bare (`1`), text bare when it cannot be mistaken for anything
/// else (`agent0`), otherwise double-quoted (`"1"`, `"yes"`, `"a: b"`).
pub(crate) fn name(n: &AgentName) -> String {
    match n {
        AgentName::Int(i) => i.to_string(),
        AgentName::Str(s) => {
            let plain = s.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
                && s.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
                && !YAML11_RESERVED.contains(&s.to_ascii_lowercase().as_str());
            if plain {
                s.clone()
            } else {
                quoted(s)
            }
        }
    }
}

/// A double-quoted YAML string. Characters YAML does not allow raw in a file (controls,
/// DEL, U+FFFE, U+FFFF), and those it would treat as line breaks or a byte
/// order mark (NEL, U+2028, U+2029, U+FEFF), are written as escapes, so both libyaml and
/// PyYAML read the exact text back.
pub(crate) fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if raw_is_safe(c) => out.push(c),
            c if (c as u32) <= 0xFF => out.push_str(&format!("\\x{:02X}", c as u32)),
            c if (c as u32) <= 0xFFFF => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push_str(&format!("\\U{:08X}", c as u32)),
        }
    }
    out.push('"');
    out
}

/// YAML's printable set, less the characters that are line breaks or a byte order mark.
fn raw_is_safe(c: char) -> bool {
    matches!(c,
        '\u{20}'..='\u{7E}' | '\u{A0}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..='\u{10FFFF}')
        && !matches!(c, '\u{2028}' | '\u{2029}' | '\u{FEFF}')
}

pub(crate) fn cell(c: Cell) -> String {
    format!("[{}, {}]", c.x, c.y)
}

/// A float that reads back bit for bit. Rust's shortest round-trip form, adjusted where
/// PyYAML's YAML 1.1 float pattern is stricter: it needs a `.` and a signed exponent, so
/// `1e-7` (which PyYAML would read as text) is written `1.0e-7`.
pub(crate) fn float(v: f64) -> String {
    if v.is_nan() {
        return ".nan".to_owned();
    }
    if v.is_infinite() {
        return if v > 0.0 { ".inf" } else { "-.inf" }.to_owned();
    }
    let s = format!("{v:?}");
    match s.split_once('e') {
        Some((mantissa, exponent)) => {
            let mantissa = if mantissa.contains('.') {
                mantissa.to_owned()
            } else {
                format!("{mantissa}.0")
            };
            let exponent = if exponent.starts_with('-') {
                exponent.to_owned()
            } else {
                format!("+{exponent}")
            };
            format!("{mantissa}e{exponent}")
        }
        None => s,
    }
}

/// A coordinate of a grid plan: an integer when it is one (it always is for plans made on
/// the grid), otherwise a float so that nothing is lost.
pub(crate) fn grid_coord(v: f64) -> String {
    // 2^53: beyond it not every integer is a float, and i64 conversion is exact below it.
    const EXACT_INT_LIMIT: f64 = 9_007_199_254_740_992.0;
    if v.fract() == 0.0 && v.abs() < EXACT_INT_LIMIT {
        format!("{}", v as i64)
    } else {
        float(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_would_change_type_are_quoted() {
        assert_eq!(name(&AgentName::Int(-3)), "-3");
        assert_eq!(name(&AgentName::Str("agent0".into())), "agent0");
        assert_eq!(name(&AgentName::Str("1".into())), "\"1\"");
        assert_eq!(name(&AgentName::Str("Yes".into())), "\"Yes\"");
        assert_eq!(name(&AgentName::Str("a b".into())), "\"a b\"");
        assert_eq!(name(&AgentName::Str("x\"\n".into())), "\"x\\\"\\n\"");
        assert_eq!(
            name(&AgentName::Str(
                "\u{7f}\u{85}é\u{2028}\u{1F600}\u{FFFE}".into()
            )),
            "\"\\x7F\\x85é\\u2028\u{1F600}\\uFFFE\""
        );
    }

    #[test]
    fn floats_have_a_point_and_a_signed_exponent() {
        assert_eq!(float(9.0), "9.0");
        assert_eq!(float(7.503861061643166), "7.503861061643166");
        assert_eq!(float(1e-7), "1.0e-7");
        assert_eq!(float(2.5e20), "2.5e+20");
        assert_eq!(float(-0.0), "-0.0");
        assert_eq!(float(f64::NAN), ".nan");
        assert_eq!(grid_coord(3.0), "3");
        assert_eq!(grid_coord(-3.0), "-3");
        assert_eq!(grid_coord(0.5), "0.5");
    }
}
