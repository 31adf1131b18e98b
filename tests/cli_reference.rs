//! `docs/cli-reference.md` is `biped --help` and every command's `--help`, as
//! this build prints them: the command guide generated from clap (issue 23),
//! so it cannot drift from the flags. The test fails when the file differs
//! from what the binary prints; regenerate with
//!
//! ```sh
//! BIPED_BLESS=1 cargo test --test cli_reference
//! git diff docs/cli-reference.md
//! ```
//!
//! The commands are taken from `biped --help`'s own list, so a new command
//! joins the page without this file changing.

use std::path::Path;
use std::process::Command;

const PAGE: &str = "docs/cli-reference.md";

fn help(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_biped"))
        .args(args)
        .arg("--help")
        // clap wraps to the terminal; a fixed width keeps the page the same everywhere.
        .env("COLUMNS", "100")
        .env_remove("RUST_LOG")
        .output()
        .expect("biped runs");
    assert!(out.status.success(), "biped {args:?} --help exited {:?}", out.status);
    String::from_utf8(out.stdout).expect("help is UTF-8")
}

/// The command names of `biped --help`'s `Commands:` section (without `help`).
fn commands(top: &str) -> Vec<String> {
    top.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(str::to_owned)
        .collect()
}

fn page() -> String {
    let top = help(&[]);
    let cmds = commands(&top);
    assert!(cmds.len() >= 10, "`biped --help` lists the commands: {cmds:?}");
    let mut s = String::from(
        "# Command reference\n\n\
         Every command's `--help`, as the program prints it. Generated: do not edit; \
         `BIPED_BLESS=1 cargo test --test cli_reference` rewrites it and the test fails \
         when it is stale (`tests/cli_reference.rs`). Examples and exit codes: \
         [commands.md](commands.md).\n\n",
    );
    s.push_str(&cmds.iter().map(|c| format!("[`{c}`](#biped-{c})")).collect::<Vec<_>>().join(" · "));
    s.push_str("\n\n## biped\n\n```text\n");
    s.push_str(&top);
    s.push_str("```\n");
    for c in &cmds {
        s.push_str(&format!("\n## biped {c}\n\n```text\n"));
        s.push_str(&help(&[c]));
        s.push_str("```\n");
    }
    s
}

#[test]
fn the_reference_page_is_the_programs_own_help() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(PAGE);
    let want = page();
    if std::env::var_os("BIPED_BLESS").is_some() {
        std::fs::write(&path, &want).expect("write the page");
        return;
    }
    let have = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{PAGE}: {e}; generate it with BIPED_BLESS=1 cargo test --test cli_reference"));
    if have != want {
        let line = have
            .lines()
            .zip(want.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(have.lines().count().min(want.lines().count()));
        panic!(
            "{PAGE} is not what the program prints (first difference at line {}): regenerate with \
             BIPED_BLESS=1 cargo test --test cli_reference and review git diff {PAGE}",
            line + 1
        );
    }
}

#[test]
fn the_command_list_is_read_from_the_help() {
    let top = "Usage: biped\n\nCommands:\n  model  Masses\n  fk     Forward\n  help   Print\n\nOptions:\n  --out\n";
    assert_eq!(commands(top), ["model", "fk"]);
}
