//! Where a settings key is written in an experiment file, so that a value refused by the
//! settings check can be reported at its line (`bad.toml:12: …`), as parse errors are.

/// The 1-based line of the first place `text` (an experiment file) sets settings key `dotted`
/// (e.g. `learner.rotation_step_deg`): a `key = …` line under `[settings.learner]`, or a line
/// naming the quoted dotted key (a sweep axis, a `with` companion, a `[quick]` override).
/// `None` when the key is not written (a default refused together with another value).
pub(crate) fn line_of_key(text: &str, dotted: &str) -> Option<usize> {
    let (table, key) = dotted.rsplit_once('.')?;
    let settings_table = format!("settings.{table}");
    let quoted = format!("\"{dotted}\"");
    let mut current = String::new();
    for (index, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.starts_with('[') {
            current = line.trim_matches(['[', ']']).trim().to_string();
            continue;
        }
        let assigned = line
            .split_once('=')
            .map(|(name, _)| name.trim().trim_matches('"'));
        if (current == settings_table && assigned == Some(key)) || line.contains(&quoted) {
            return Some(index + 1);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_found_in_their_table_or_quoted() {
        let text = "name = \"x\"\n[settings.learner]\ntau = 0.5\nrotation_step_deg = 0\n\
                    [[sweep]]\nkey = \"robot.compass_error_deg\"\nvalues = [1.0]\n";
        assert_eq!(line_of_key(text, "learner.rotation_step_deg"), Some(4));
        assert_eq!(line_of_key(text, "robot.compass_error_deg"), Some(6));
        assert_eq!(line_of_key(text, "learner.rotation_window_deg"), None);
        // The same name under another table is not the key.
        assert_eq!(line_of_key(text, "sonar.tau"), None);
        assert_eq!(line_of_key(text, "no_table"), None);
    }
}
