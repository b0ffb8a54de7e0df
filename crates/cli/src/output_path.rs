//! Checks of the files and flags a subcommand is given, made before any work so that a wrong
//! name fails at once and leaves nothing half written.

use anyhow::{Result, bail};
use placelearn_sim::SimError;
use std::path::Path;

/// Refuses `path` unless it ends in one of `extensions` (compared without case).
pub fn check_extension(path: &Path, flag: &str, extensions: &[&str]) -> Result<()> {
    let ok = path.extension().is_some_and(|e| {
        extensions
            .iter()
            .any(|x| e.to_string_lossy().eq_ignore_ascii_case(x))
    });
    if !ok {
        let allowed: Vec<String> = extensions.iter().map(|x| format!(".{x}")).collect();
        bail!(
            "invalid {flag} {}: the file name must end in {}",
            path.display(),
            allowed.join(" or ")
        );
    }
    Ok(())
}

/// Refuses an image file name that is neither `.png` nor `.svg`.
pub fn check_image_extension(path: &Path, flag: &str) -> Result<()> {
    check_extension(path, flag, &["png", "svg"])
}

/// A library parameter error told as the command-line flag that set it: the field `door_width_m`
/// becomes `--door-width-m`.
pub fn as_flag(e: SimError) -> anyhow::Error {
    match e {
        SimError::InvalidParameter { key, .. } => {
            let flag = format!("--{}", key.replace('_', "-"));
            as_named_flag(e, &flag)
        }
        other => other.into(),
    }
}

/// A library parameter error told as the flag `flag` that set it.
pub fn as_named_flag(e: SimError, flag: &str) -> anyhow::Error {
    match e {
        SimError::InvalidParameter { value, allowed, .. } => {
            anyhow::anyhow!("invalid {flag} {value}: allowed range is {allowed}")
        }
        other => other.into(),
    }
}

/// The folder a run of `scale` writes into: `output` for a full-scale run, its `quick/`
/// subfolder for `--quick`, so a quick run never overwrites a full-scale CSV or figure.
pub fn scale_folder(output: &Path, quick: bool) -> std::path::PathBuf {
    if quick {
        output.join("quick")
    } else {
        output.to_path_buf()
    }
}
