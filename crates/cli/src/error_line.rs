//! Errors as the tool prints them: one line, the error and its causes, and clap's usage errors
//! folded to their first paragraph and tip.

/// A message on one line: newlines folded into spaces.
fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The error and its causes on one line, leaving out a cause whose text is already shown (the
/// harness's errors print their source themselves).
pub fn error_line(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = one_line(&cause.to_string());
        if !out.contains(&text) {
            if !out.is_empty() {
                out.push_str(": ");
            }
            out.push_str(&text);
        }
    }
    out
}

/// A clap error on one line: its first paragraph and any tip.
pub fn clap_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let mut paragraphs = text.split("\n\n");
    let mut out = one_line(paragraphs.next().unwrap_or("invalid arguments"));
    for tip in paragraphs.flat_map(str::lines).map(str::trim) {
        if tip.starts_with("tip:") {
            out.push_str("; ");
            out.push_str(tip);
        }
    }
    let out = out.strip_prefix("error: ").unwrap_or(&out).to_string();
    format!("{out}; see --help")
}
