//! Fixtures of the command-line tool's tests: the workspace, the office, scratch folders, and
//! running the built binary (`args!`, `ok`, `fails`, `png_size`).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The workspace root.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The office environment file, as an argument.
pub fn office() -> String {
    workspace()
        .join("configs/office.toml")
        .display()
        .to_string()
}

/// A fresh, empty folder for one test, removed when dropped.
pub struct TempDir(pub PathBuf);

impl TempDir {
    /// A fresh folder named after the test.
    pub fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("placelearn-cli-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    /// The path of `name` inside, as an argument.
    pub fn file(&self, name: &str) -> String {
        self.0.join(name).display().to_string()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Writes a small experiment file named `name` into `dir` (header: name, title, the office,
/// seed 7; then `body`) and returns its path.
pub fn write_experiment(dir: &Path, name: &str, body: &str) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    let text = format!(
        "name = \"{name}\"\ntitle = \"test {name}\"\nenvironment = {:?}\nseed = 7\n{body}",
        office()
    );
    std::fs::write(&path, text).unwrap();
    path
}

/// Command-line arguments from a template: whitespace-separated words, each `{}` replaced by the
/// next value (so values may contain spaces).
#[allow(unused_macros)]
macro_rules! args {
    ($template:expr $(, $value:expr)* $(,)?) => {{
        let mut values = vec![$(($value).to_string()),*].into_iter();
        $template
            .split_whitespace()
            .map(|w| if w == "{}" { values.next().expect("a value per {}") } else { w.to_string() })
            .collect::<Vec<String>>()
    }};
}

/// Exit code, standard output and standard error of one run.
pub fn placelearn(args: &[String]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_placelearn"))
        .args(args)
        .output()
        .expect("run placelearn");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (
        out.status.code().unwrap_or(-1),
        text(&out.stdout),
        text(&out.stderr),
    )
}

/// Runs and expects success; returns standard output.
pub fn ok(args: Vec<String>) -> String {
    let (code, stdout, stderr) = placelearn(&args);
    assert_eq!(code, 0, "{args:?}\nstdout: {stdout}\nstderr: {stderr}");
    stdout
}

/// Runs and expects a one-line error and no panic; returns it.
pub fn fails(args: Vec<String>) -> String {
    let (code, stdout, stderr) = placelearn(&args);
    assert_ne!(code, 0, "{args:?} should fail: {stdout}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "not one line: {stderr}"
    );
    assert!(stderr.starts_with("error: "), "{stderr}");
    stderr
}

/// Width and height of a PNG from its IHDR chunk.
pub fn png_size(path: &str) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{path} is not a PNG");
    let be = |i: usize| u32::from_be_bytes(b[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}
