//! One study in a child process, for its own wall time and peak resident memory: the xtask
//! binary runs itself as `cargo xtask run-study FILE [--quick] -o DIR` (the same
//! `run_experiment` as the in-process reproduction: CSV, then figures), and the parent reaps it
//! with `wait4`, whose `rusage.ru_maxrss` is that child's peak resident set (KiB on Linux).

use crate::budget::Measured;
use anyhow::{Context, bail};
use placelearn_harness::{
    experiment::{Experiment, Scale},
    ops::run_experiment,
    progress::TerminalProgress,
    study::{RunOptions, StudyRunner},
};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of the hidden `run-study` command (the child's side).
#[derive(clap::Args)]
pub struct Args {
    /// The experiment file.
    experiment: PathBuf,
    /// At quick scale.
    #[arg(long)]
    quick: bool,
    /// Output folder.
    #[arg(short, long)]
    output: PathBuf,
}

/// The child's side: runs one study, recomputing every condition.
pub fn run(args: Args) -> anyhow::Result<()> {
    let scale = if args.quick {
        Scale::Quick
    } else {
        Scale::Full
    };
    let exp = Experiment::load(&args.experiment, scale)?;
    let options = RunOptions {
        force: true,
        stop_after: None,
    };
    run_experiment(
        &mut StudyRunner::new(),
        &exp,
        &args.output,
        options,
        &TerminalProgress::default(),
    )?
    .with_context(|| format!("{} stopped early", exp.name()))?;
    Ok(())
}

/// The parent's side: runs `exp` in a child process into `out_dir` and returns its wall time
/// and peak resident set.
pub fn measure(exp: &Experiment, scale: Scale, out_dir: &Path) -> anyhow::Result<Measured> {
    let exe = std::env::current_exe().context("locating the xtask binary")?;
    let mut cmd = std::process::Command::new(exe);
    cmd.arg("run-study").arg(&exp.path).arg("-o").arg(out_dir);
    if scale == Scale::Quick {
        cmd.arg("--quick");
    }
    let start = Instant::now();
    let child = cmd
        .spawn()
        .with_context(|| format!("starting the child for {}", exp.name()))?;
    let (status, usage) = wait_with_usage(child.id())?;
    let wall_s = start.elapsed().as_secs_f64();
    if !(libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0) {
        bail!(
            "{}: the study's child process failed ({status:#x})",
            exp.name()
        );
    }
    Ok(Measured {
        wall_s,
        peak_mib: usage.ru_maxrss as f64 / 1024.0,
    })
}

/// Reaps child `pid`, returning its wait status and resource usage.
fn wait_with_usage(pid: u32) -> anyhow::Result<(libc::c_int, libc::rusage)> {
    let mut status: libc::c_int = 0;
    // SAFETY: an all-zero `rusage` is a valid value of that plain C struct; wait4 fills it.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    loop {
        // SAFETY: `status` and `usage` are valid for writes for the duration of the call, and
        // `pid` is our own unreaped child (std's `Child` is dropped without waiting).
        let r = unsafe { libc::wait4(pid as libc::pid_t, &mut status, 0, &mut usage) };
        if r == pid as libc::pid_t {
            return Ok((status, usage));
        }
        let e = std::io::Error::last_os_error();
        if e.kind() != std::io::ErrorKind::Interrupted {
            return Err(e).context("waiting for the study's child process");
        }
    }
}
