//! What makes REPORT.md a page a reader takes in at a glance, as one check: at most
//! [`MAX_LINES`] lines, no line of [`REPEAT_WIDTH`] or more characters printed twice, and every
//! row of the claims table with the paper's figure, ours and the verdict filled in.

/// The most lines REPORT.md may have.
pub const MAX_LINES: usize = 250;

/// Lines at least this many characters long may not appear twice.
pub const REPEAT_WIDTH: usize = 60;

/// The claims table's header line starts with this.
pub const CLAIMS_HEADER: &str = "| claim | paper | ours";

/// Every way `report` breaks the shape, in words (empty when it holds).
pub fn shape_problems(report: &str) -> Vec<String> {
    let mut problems = Vec::new();
    let lines: Vec<&str> = report.lines().collect();
    if lines.len() > MAX_LINES {
        problems.push(format!("{} lines, more than {MAX_LINES}", lines.len()));
    }
    for (i, line) in lines.iter().enumerate() {
        if line.chars().count() >= REPEAT_WIDTH
            && let Some(j) = lines[..i].iter().position(|l| l == line)
        {
            problems.push(format!("line {} repeats line {}: {line}", i + 1, j + 1));
        }
    }
    match lines.iter().position(|l| l.starts_with(CLAIMS_HEADER)) {
        None => problems.push("no claims table".into()),
        Some(h) => {
            let rows: Vec<&str> = lines[h + 2..]
                .iter()
                .take_while(|l| l.starts_with('|'))
                .copied()
                .collect();
            if rows.is_empty() {
                problems.push("the claims table has no rows".into());
            }
            for row in rows {
                let cells: Vec<&str> = row.trim_matches('|').split(" | ").map(str::trim).collect();
                let filled = |i: usize| cells.get(i).is_some_and(|c| !c.is_empty() && *c != "—");
                if cells.len() != 5 || !(filled(1) && filled(2) && filled(3)) {
                    problems.push(format!("claim row without paper, ours or verdict: {row}"));
                }
            }
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE: &str = "| claim | paper | ours | verdict | figure |\n|---|---|---|---|---|\n";

    #[test]
    fn a_good_report_holds() {
        let report = format!(
            "# r\n\n{TABLE}| **1** rises | \"70%\" (Fig. 3a) | 87.7% ± 3.1% | **reproduced** | — |\n"
        );
        assert_eq!(shape_problems(&report), Vec::<String>::new());
    }

    #[test]
    fn each_break_is_named() {
        let long = "x".repeat(REPEAT_WIDTH);
        let short = "y".repeat(REPEAT_WIDTH - 1);
        let report = format!(
            "{long}\n{short}\n{short}\n{TABLE}| **1** rises |  | 87.7% | **reproduced** | — |\n{long}\n"
        );
        let p = shape_problems(&report);
        assert_eq!(p.len(), 2, "{p:?}");
        assert!(p[0].starts_with("line 7 repeats line 1"), "{p:?}");
        assert!(p[1].starts_with("claim row without paper"), "{p:?}");
        let tall = format!("{TABLE}| a | b | c | d | e |\n{}", "\n".repeat(MAX_LINES));
        assert!(shape_problems(&tall)[0].contains("more than 250"));
        assert_eq!(shape_problems("# r\n"), vec!["no claims table".to_string()]);
    }
}
