//! Running the `hill` binary as a process, shared by the CLI test files.
//!
//! Every run asserts that the program did not panic; `ok` and `fails` add what success
//! and a reported error look like (exit code, `error: …` on stderr, nothing on stdout).

#![allow(dead_code)] // each test file uses its own subset

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use serde_json::Value;

/// What one run of `hill` left behind.
pub struct Out {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Run `hill args`, feeding `stdin` if given; assert it exited normally without a panic.
pub fn run(args: &[&str], stdin: Option<&str>) -> Out {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hill"))
        .args(args)
        .stdin(if stdin.is_some() { Stdio::piped() } else { Stdio::null() })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("hill runs");
    if let Some(text) = stdin {
        // A program that rejects its options exits without reading stdin: a broken pipe
        // here is that, not a failure of the test.
        match child.stdin.take().unwrap().write_all(text.as_bytes()) {
            Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => panic!("writing stdin: {e}"),
            _ => {}
        }
    }
    let o = child.wait_with_output().unwrap();
    let out = Out {
        code: o.status.code().expect("exited normally"),
        stdout: String::from_utf8(o.stdout).unwrap(),
        stderr: String::from_utf8(o.stderr).unwrap(),
    };
    assert!(!out.stderr.contains("panicked"), "panic: {}", out.stderr);
    out
}

/// Run `hill args`, expect success and a silent stderr, return stdout.
pub fn ok_with(args: &[&str], stdin: Option<&str>) -> String {
    let o = run(args, stdin);
    assert_eq!(o.code, 0, "hill {args:?} failed: {}", o.stderr);
    assert!(o.stderr.is_empty(), "{}", o.stderr);
    o.stdout
}

/// Run `hill args`, expect exit `code` with an `error: …` message and an empty stdout,
/// return stderr.
pub fn fails(args: &[&str], stdin: Option<&str>, code: i32) -> String {
    let o = run(args, stdin);
    assert_eq!(o.code, code, "hill {args:?}: {}", o.stderr);
    assert!(o.stderr.starts_with("error: "), "{}", o.stderr);
    assert!(o.stdout.is_empty(), "{}", o.stdout);
    o.stderr
}

/// Parse `text` as JSON, showing it if it is not.
pub fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("invalid JSON ({e}): {text}"))
}

/// A fresh directory for one test's files (`suite` and `test` keep runs apart).
pub fn temp_dir(suite: &str, test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hill-{suite}-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Write `text` to `dir/name`, return the path as a string (for an argument).
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}
