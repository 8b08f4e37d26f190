//! Every `planlab …` command the README shows runs as written on a plain clone: each line of
//! a ```sh block that starts with `planlab ` runs through bash, in README order, in one
//! scratch folder that sees the repository's `examples/`, `static/` and `tests/` as the
//! README assumes (it is written from the repository's root), with the release binary first
//! on PATH. A block preceded by `<!-- readme-commands: skip (why) -->` is left out and
//! counted; the reason is part of the README.
//!
//! Release only (`cargo test --release -p planlab --test readme_commands`): the README's
//! benchmarks sample 20 seeds of RRT*, minutes unoptimised.

#![cfg(not(target_arch = "wasm32"))]

use std::path::{Path, PathBuf};
use std::process::Command;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
const SKIP_MARK: &str = "<!-- readme-commands: skip";

/// The README's `planlab` command lines, in order, and how many were skipped by a mark.
fn readme_commands(readme: &str) -> (Vec<String>, usize) {
    let mut commands = Vec::new();
    let mut skipped = 0;
    let mut in_block = false;
    let mut skip_block = false;
    let mut previous = "";
    // The first lines of a command continued with a trailing backslash.
    let mut continued: Option<String> = None;
    for line in readme.lines() {
        let trimmed = line.trim();
        if trimmed.starts_with("```") {
            if in_block {
                in_block = false;
            } else if trimmed == "```sh" {
                in_block = true;
                skip_block = previous.trim().starts_with(SKIP_MARK);
            }
        } else if in_block && (trimmed.starts_with("planlab ") || continued.is_some()) {
            // A trailing comment is the README's explanation, not part of the command.
            let words = trimmed.split("  #").next().unwrap().trim();
            let command = match continued.take() {
                Some(start) => format!("{start} {words}"),
                None => words.to_string(),
            };
            if let Some(start) = command.strip_suffix('\\') {
                continued = Some(start.trim_end().to_string());
            } else if skip_block {
                skipped += 1;
            } else {
                commands.push(command);
            }
        }
        if !trimmed.is_empty() {
            previous = line;
        }
    }
    (commands, skipped)
}

#[test]
fn the_parser_finds_commands_and_honours_the_skip_mark() {
    let readme =
        "text\n```sh\nplanlab a x.yaml   # why\ncargo b\nplanlab e \\\n  --f 1  # g\n```\n\
                  <!-- readme-commands: skip (slow) -->\n```sh\nplanlab c\n```\n\
                  ```yaml\nplanlab d\n```\n";
    let expected = vec![
        "planlab a x.yaml".to_string(),
        "planlab e --f 1".to_string(),
    ];
    assert_eq!(readme_commands(readme), (expected, 1));
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "the README's benchmarks: run with --release"
)]
fn every_readme_command_runs_as_written() {
    let readme = std::fs::read_to_string(format!("{ROOT}/README.md")).unwrap();
    let (commands, skipped) = readme_commands(&readme);
    assert!(
        commands.len() >= 10,
        "only {} commands found in the README",
        commands.len()
    );
    let scratch = scratch_folder();
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_planlab")).parent().unwrap();
    let path = format!("{}:{}", bin_dir.display(), std::env::var("PATH").unwrap());
    let mut failures = Vec::new();
    for command in &commands {
        let out = Command::new("bash")
            .args(["-c", command])
            .current_dir(&scratch)
            .env("PATH", &path)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        if !out.status.success() || stderr.contains("panicked") {
            failures.push(format!(
                "`{command}` exited {:?}:\n{stderr}",
                out.status.code()
            ));
        }
    }
    eprintln!(
        "README: {} commands run, {skipped} skipped by a mark",
        commands.len()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A fresh folder with the repository's example, static and test files linked in.
fn scratch_folder() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("planlab-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for name in ["examples", "static", "tests"] {
        let target = Path::new(ROOT).join(name).canonicalize().unwrap();
        std::os::unix::fs::symlink(target, dir.join(name)).unwrap();
    }
    dir
}
