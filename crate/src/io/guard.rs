//! What every YAML reader checks before serde_yaml sees the text, and how serde_yaml's few
//! place-less refusals are given a place. serde_yaml (libyaml underneath) takes time that grows
//! quadratically with nesting depth and refuses a byte-order mark, a second document and an
//! alias bomb without saying where; the cheap line scan here answers all of those at once,
//! with the line, before any parsing starts.

use super::LoadError;

/// The largest file any reader takes. Far above every lab, benchmark or MovingAI file (the
/// biggest are a few hundred kB; a plan for 1 000 robots over 1 000 steps is about 30 MB),
/// and small enough that the parsed tree fits comfortably in memory, natively and in a
/// browser tab.
pub const MAX_INPUT_BYTES: usize = 64 << 20;

/// The deepest nesting of lists and mappings a YAML file may have. Lab files nest four
/// levels (`agents`, an agent, `fetch`, a cell); the pre-scan stops at the first line that
/// goes deeper, so 100 000 `[` are refused at once instead of parsing for minutes.
pub const MAX_NESTING: usize = 64;

/// The longest robot name, in characters. A YAML simple key is at most 1 024 characters
/// (libyaml and PyYAML both refuse longer ones), and a plan's schedule is keyed by name,
/// so a longer name would make a plan nobody can read back.
pub const MAX_NAME_CHARS: usize = 256;

/// The most aliases (`*name`) a YAML file may use; see `prepare`.
pub const MAX_ALIASES: usize = 16;

/// The size check shared by every reader: files, standard input and the page's imports.
pub fn check_size(bytes: usize) -> Result<(), LoadError> {
    if bytes <= MAX_INPUT_BYTES {
        Ok(())
    } else {
        Err(LoadError::shape(
            "",
            format!(
                "the input is larger than the {} MB limit (planlab's files are at most a few MB)",
                MAX_INPUT_BYTES >> 20
            ),
        ))
    }
}

/// The text serde_yaml should parse: a leading byte-order mark dropped (Windows editors
/// write one; PyYAML accepts it), after checking the size, that there is one document, and
/// that nesting stays within [`MAX_NESTING`].
pub(crate) fn prepare(text: &str) -> Result<&str, LoadError> {
    check_size(text.len())?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    one_document(text)?;
    nesting(text)?;
    aliases(text)?;
    Ok(text)
}

/// Refuses a file with more than [`MAX_ALIASES`] aliases at the first one too many: an alias
/// bomb (each anchor a list of aliases to the one before) needs dozens, planlab files need
/// none, and serde_yaml takes seconds to find that the expansion is too large.
fn aliases(text: &str) -> Result<(), LoadError> {
    match alias_places(text).nth(MAX_ALIASES) {
        None => Ok(()),
        Some((line, column)) => Err(LoadError::syntax(
            line,
            Some(column),
            format!(
                "more than {MAX_ALIASES} aliases (an alias bomb?); planlab files need no aliases"
            ),
        )),
    }
}

/// A `---` line, or `--- content`.
fn is_document_start(line: &str) -> bool {
    line.strip_prefix("---")
        .is_some_and(|rest| rest.is_empty() || rest.starts_with([' ', '\t']))
}

fn is_document_end(line: &str) -> bool {
    line.strip_prefix("...")
        .is_some_and(|rest| rest.trim().is_empty() || rest.trim_start().starts_with('#'))
}

/// Blank lines, comments and directives (`%YAML 1.1`) hold no content.
fn is_empty_line(line: &str) -> bool {
    let t = line.trim();
    t.is_empty() || t.starts_with('#') || line.starts_with('%')
}

/// One document: a leading `---` is fine (PyYAML's `dump` writes one), any later start of a
/// document is refused at its line. Document markers are only markers at column 0, inside
/// any scalar too, so a line scan finds them exactly.
fn one_document(text: &str) -> Result<(), LoadError> {
    let mut content_seen = false;
    let mut ended = false;
    for (i, line) in text.lines().enumerate() {
        let second = || {
            LoadError::syntax(
                i + 1,
                None,
                "a second YAML document starts here; a planlab file holds one document",
            )
        };
        if is_document_start(line) {
            if content_seen || ended {
                return Err(second());
            }
            content_seen = !is_empty_line(&line[3..]);
        } else if is_document_end(line) {
            ended = true;
        } else if !is_empty_line(line) {
            if ended {
                return Err(second());
            }
            content_seen = true;
        }
    }
    Ok(())
}

/// Refuses the first place where lists and mappings nest deeper than [`MAX_NESTING`]. Flow
/// brackets are counted outside quotes and comments; block nesting is the stack of
/// indentations plus the `- ` entries that open a line. An estimate that can only err high
/// by a level or two, which the limit's margin absorbs.
fn nesting(text: &str) -> Result<(), LoadError> {
    let mut flow = 0usize;
    let mut indents: Vec<usize> = Vec::new();
    let mut quote: Option<char> = None;
    for (i, line) in text.lines().enumerate() {
        let too_deep = |column: usize| {
            LoadError::syntax(
                i + 1,
                Some(column),
                format!(
                    "lists and mappings nest more than {MAX_NESTING} levels deep here \
                     (planlab files need four)"
                ),
            )
        };
        if quote.is_none() && flow == 0 && !is_empty_line(line) {
            let indent = line.len() - line.trim_start_matches(' ').len();
            while indents.last().is_some_and(|&top| top > indent) {
                indents.pop();
            }
            if indents.last() != Some(&indent) {
                indents.push(indent);
            }
            let mut rest = &line[indent..];
            let mut dashes = 0;
            while let Some(r) = rest.strip_prefix("- ") {
                dashes += 1;
                rest = r.trim_start_matches(' ');
            }
            if indents.len() + dashes > MAX_NESTING {
                return Err(too_deep(indent + 1));
            }
        }
        let block = indents.len();
        let mut previous = ' ';
        // Inside a plain word (`x[1`) a bracket is text; after an opening one it opens again.
        let mut opened = false;
        for (column, c) in line.chars().enumerate() {
            let after_opening = std::mem::take(&mut opened);
            match quote {
                Some('"') if c == '"' && previous != '\\' => quote = None,
                Some('\'') if c == '\'' => quote = None,
                Some(_) => {}
                None => {
                    let starts_token =
                        previous.is_whitespace() || ",:".contains(previous) || after_opening;
                    match c {
                        '#' if previous.is_whitespace() => break,
                        '"' | '\'' if starts_token => quote = Some(c),
                        '[' | '{' if starts_token => {
                            flow += 1;
                            opened = true;
                            if flow + block > MAX_NESTING {
                                return Err(too_deep(column + 1));
                            }
                        }
                        ']' | '}' => flow = flow.saturating_sub(1),
                        _ => {}
                    }
                }
            }
            // A backslash escaped by a backslash does not escape the next quote.
            previous = if previous == '\\' && c == '\\' {
                ' '
            } else {
                c
            };
        }
    }
    Ok(())
}

/// serde_yaml's error, with a place where serde_yaml gives none: an alias bomb at the first
/// alias, a document whose first line is indented at the line that undoes it.
pub(crate) fn explain(err: serde_yaml::Error, text: &str) -> LoadError {
    if err.location().is_some() {
        return LoadError::from_yaml(err);
    }
    let message = err.to_string();
    if message.contains("repetition limit") || message.contains("recursion limit") {
        let (line, column) = first_alias(text).unwrap_or((1, 1));
        return LoadError::syntax(
            line,
            Some(column),
            "aliases here expand to too many nodes (an alias bomb?); planlab files need no \
             aliases",
        );
    }
    if message.contains("more than one document") {
        if let Some(line) = less_indented_than_first(text) {
            return LoadError::syntax(
                line,
                None,
                "this line is indented less than the first line of the document; the top \
                 level starts at the first line's column",
            );
        }
    }
    LoadError::from_yaml(err)
}

/// Line and column of every `*alias` outside comments (a `*` that starts a token).
fn alias_places(text: &str) -> impl Iterator<Item = (usize, usize)> + '_ {
    text.lines().enumerate().flat_map(|(i, line)| {
        let mut previous = ' ';
        let mut places = Vec::new();
        for (column, c) in line.chars().enumerate() {
            if c == '#' && previous.is_whitespace() {
                break;
            }
            if c == '*' && (previous.is_whitespace() || "[{,:".contains(previous)) {
                places.push((i + 1, column + 1));
            }
            previous = c;
        }
        places
    })
}

fn first_alias(text: &str) -> Option<(usize, usize)> {
    alias_places(text).next()
}

fn less_indented_than_first(text: &str) -> Option<usize> {
    let indent = |l: &str| l.len() - l.trim_start().len();
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !is_empty_line(l) && !is_document_start(l));
    let (_, first) = lines.next()?;
    let first_indent = indent(first);
    lines
        .find(|(_, l)| indent(l) < first_indent)
        .map(|(i, _)| i + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refusal(text: &str) -> String {
        prepare(text).unwrap_err().to_string()
    }

    #[test]
    fn a_byte_order_mark_and_a_leading_document_start_are_accepted() {
        assert_eq!(prepare("\u{feff}a: 1\n").unwrap(), "a: 1\n");
        assert!(prepare("# c\n---\na: 1\n...\n").is_ok());
        assert!(prepare("--- {a: 1}\n").is_ok());
    }

    #[test]
    fn a_second_document_is_refused_at_its_line() {
        assert_eq!(
            refusal("a: 1\n---\nb: 2\n"),
            "line 2: a second YAML document starts here; a planlab file holds one document"
        );
        assert!(refusal("--- {a: 1}\n--- {b: 2}\n").starts_with("line 2:"));
        assert!(refusal("a: 1\n...\nb: 2\n").starts_with("line 3:"));
        // Not markers: inside a line, or `----`.
        assert!(prepare("a: ---\nb: '---'\n----: 1\n").is_ok());
    }

    #[test]
    fn deep_nesting_is_refused_at_once_with_its_place() {
        let flow = format!("agents: {}", "[".repeat(100_000));
        assert_eq!(
            refusal(&flow),
            format!(
                "line 1, column {}: lists and mappings nest more than 64 levels deep here \
                 (planlab files need four)",
                9 + MAX_NESTING - 1
            )
        );
        let dashes = format!("agents:\n{}x\n", "- ".repeat(100));
        assert!(refusal(&dashes).starts_with("line 2, column 1:"));
        let block: String = (0..100)
            .map(|i| format!("{}k{i}:\n", " ".repeat(i)))
            .collect();
        assert!(refusal(&block).starts_with("line 6"), "{}", refusal(&block));
    }

    #[test]
    fn brackets_in_quotes_comments_and_words_do_not_count() {
        let text = format!(
            "a: '{0}'\nb: \"{0}\\\"{0}\"\nc: x{0} # {0}\n",
            "[".repeat(100)
        );
        assert!(prepare(&text).is_ok(), "{}", refusal(&text));
        let lab_like = "agents:\n- name: 1\n  start: [0, 0]\n  fetch: [[1, 1], [2, 2]]\n";
        assert!(prepare(lab_like).is_ok());
    }

    #[test]
    fn size_is_capped() {
        assert!(check_size(MAX_INPUT_BYTES).is_ok());
        assert!(check_size(MAX_INPUT_BYTES + 1)
            .unwrap_err()
            .to_string()
            .contains("64 MB limit"));
    }

    #[test]
    fn alias_bombs_and_indented_first_lines_get_a_place() {
        let mut bomb = String::from("a0: &a0 [x, x, x, x, x, x, x, x, x]\n");
        for i in 1..9 {
            let refs = vec![format!("*a{}", i - 1); 9].join(", ");
            bomb.push_str(&format!("a{i}: &a{i} [{refs}]\n"));
        }
        let err = serde_yaml::from_str::<serde_yaml::Value>(&bomb).unwrap_err();
        assert!(explain(err, &bomb)
            .to_string()
            .starts_with("line 2, column 10: aliases here expand"));
        let many = format!("a: &a 1\nb: [{}]\n", vec!["*a"; 70].join(", "));
        assert_eq!(
            prepare(&many).unwrap_err().to_string(),
            format!(
                "line 2, column {}: more than 16 aliases (an alias bomb?); planlab files need \
                 no aliases",
                5 + 16 * 4
            )
        );
        let indented = "  agents: []\nmap: {}\n";
        let err = serde_yaml::from_str::<serde_yaml::Value>(indented).unwrap_err();
        assert!(explain(err, indented).to_string().starts_with("line 2: "));
    }
}
