//! Whatever the bytes, every reader returns Ok or a LoadError; none panics. Arbitrary bytes,
//! YAML-ish noise, and the lab's own files with random edits.

#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::fixture_list::LAB_FIXTURES;
use planlab::io;
use proptest::prelude::*;

fn every_reader(text: &str) {
    let _ = io::read_scenario(text);
    let _ = io::read_map(text);
    let _ = io::read_agents(text);
    let _ = io::read_plan(text);
    let _ = io::read_two_stage(text, text);
    let _ = io::read_movingai(text, text, 1);
    let _ = io::read_movingai_scen(text);
    for name in ["x.yaml", "x.map", "x.scen"] {
        if let Ok(io::Document::Scenario(s)) = io::detect(name, text) {
            // What we read, we can write and read back.
            assert_eq!(io::read_scenario(&io::write_scenario(&s)).as_ref(), Ok(&s));
        }
    }
}

#[derive(Debug, Clone)]
enum Edit {
    Delete(usize, usize),
    Insert(usize, String),
    Replace(usize, u8),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1usize..20).prop_map(|(at, n)| Edit::Delete(at, n)),
        (any::<usize>(), "[-\\[\\]{}:,!&*|> \n\t0-9a-z.'\"#~]{1,8}")
            .prop_map(|(at, s)| Edit::Insert(at, s)),
        (any::<usize>(), any::<u8>()).prop_map(|(at, b)| Edit::Replace(at, b)),
    ]
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for e in edits {
        let len = bytes.len().max(1);
        match e {
            Edit::Delete(at, n) => {
                let start = at % len;
                let end = (start + n).min(bytes.len());
                if start < end {
                    bytes.drain(start..end);
                }
            }
            Edit::Insert(at, s) => {
                let at = at % (bytes.len() + 1);
                bytes.splice(at..at, s.bytes());
            }
            Edit::Replace(at, b) => {
                if !bytes.is_empty() {
                    let at = at % bytes.len();
                    bytes[at] = *b;
                }
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        if let Ok(text) = io::decode(&bytes) {
            every_reader(text);
        }
        every_reader(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn yaml_like_noise(text in "[-\\[\\]{}:,!&*| \n0-9a-z.'\"]{0,300}") {
        every_reader(&text);
    }

    #[test]
    fn mutated_lab_files(
        index in 0..LAB_FIXTURES.len(),
        edits in proptest::collection::vec(edit(), 1..6),
    ) {
        every_reader(&apply(LAB_FIXTURES[index].1, &edits));
    }

    /// The hostile shapes of issue 15: every reader answers at once (the guard's pre-scan)
    /// with a message that has a place, or reads the file.
    #[test]
    fn hostile_yaml_shapes(
        index in 0..LAB_FIXTURES.len(),
        opener in prop::sample::select(vec!["[", "{a: ", "- ", "{\"k\": ["]),
        depth in 1usize..3_000,
        aliases in 0usize..40,
        prefix in prop::sample::select(vec!["", "\u{feff}", "---\n", "\u{feff}---\n", "%YAML 1.1\n---\n"]),
        second in prop::sample::select(vec!["", "---\n", "...\nx: 1\n", "--- {a: 1}\n"]),
    ) {
        let lab = LAB_FIXTURES[index].1;
        let nested = format!("agents: {}", opener.repeat(depth));
        let bomb = format!(
            "a: &a [x, x]\nb: [{}]\n",
            vec!["*a"; aliases].join(", ")
        );
        for text in [format!("{prefix}{lab}"), format!("{lab}{second}{lab}"), nested, bomb] {
            every_reader(&text);
            if let Err(e) = io::detect("x.yaml", &text) {
                let message = e.to_string();
                prop_assert!(!message.is_empty() && message.len() < 600, "{}", message);
            }
        }
        // A mark before a lab file changes nothing.
        let marked = format!("{prefix}{lab}");
        prop_assert_eq!(
            io::detect("x.yaml", &marked).map_err(|e| e.to_string()),
            io::detect("x.yaml", lab).map_err(|e| e.to_string())
        );
    }

    #[test]
    fn mutated_movingai_files(edits in proptest::collection::vec(edit(), 1..6)) {
        every_reader(&apply("type octile\nheight 3\nwidth 4\nmap\n@...\n.T..\n...G\n", &edits));
        every_reader(&apply("version 1\n0\tt.map\t4\t3\t0\t0\t3\t2\t5.0\n", &edits));
    }
}
