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

    #[test]
    fn mutated_movingai_files(edits in proptest::collection::vec(edit(), 1..6)) {
        every_reader(&apply("type octile\nheight 3\nwidth 4\nmap\n@...\n.T..\n...G\n", &edits));
        every_reader(&apply("version 1\n0\tt.map\t4\t3\t0\t0\t3\t2\t5.0\n", &edits));
    }
}
