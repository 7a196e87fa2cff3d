//! The parent's side of a probe: its child process, run under a time limit,
//! its pipes read while it runs, and what its end says (docs/check.md,
//! "Time limits" and "Who broke the rule").
//!
//! The child traces on stderr `call NAME` before each call it makes and,
//! in the call-table probe, `cell N allowed` / `cell N not-allowed` before
//! each cell and `cell-end N` after it: a crash or hang is then told apart
//! as the FMU's (in a call the standard allows) or the checker's own making
//! (in or after a call the table does not allow), and the probe is resumed
//! after that cell in a fresh child.

use std::io::Read;
use std::path::Path;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// How a child ended.
pub(super) enum End {
    /// It exited (or a signal ended it) by itself.
    Exited(ExitStatus),
    /// It was still running at its limit, and was killed.
    TimedOut(Duration),
}

/// What one child process said.
pub(super) struct ChildRun {
    pub(super) end: End,
    pub(super) stdout: String,
    pub(super) stderr: String,
}

/// Runs `command` until it ends or `limit` passes (then kills it and its
/// process group: an FMU may have started processes of its own).
pub(super) fn run_limited(mut command: Command, limit: Duration) -> std::io::Result<ChildRun> {
    use std::os::unix::process::CommandExt;
    command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .process_group(0);
    let mut child = command.spawn()?;
    RUNNING.store(child.id() as i32, std::sync::atomic::Ordering::SeqCst);
    // Read both pipes while the child runs: a full pipe would stall it.
    let stdout = reader(child.stdout.take());
    let stderr = reader(child.stderr.take());
    let end = wait_limited(&mut child, limit);
    RUNNING.store(0, std::sync::atomic::Ordering::SeqCst);
    let end = end?;
    let text = |h: std::thread::JoinHandle<Vec<u8>>| {
        String::from_utf8_lossy(&h.join().unwrap_or_default()).into_owned()
    };
    Ok(ChildRun {
        end,
        stdout: text(stdout),
        stderr: text(stderr),
    })
}

/// The process group of the probe's child running now (0: none): a Ctrl-C of
/// the checker ends it too, which its own group keeps from the terminal's.
static RUNNING: std::sync::atomic::AtomicI32 = std::sync::atomic::AtomicI32::new(0);

/// Kills the probe's child running now, if any, and what it started.
pub fn end_running_probe() {
    let pid = RUNNING.swap(0, std::sync::atomic::Ordering::SeqCst);
    if pid > 0 {
        // SAFETY: a signal to the process group of our own child.
        unsafe { libc::kill(-pid, libc::SIGKILL) };
    }
}

fn reader<R: Read + Send + 'static>(pipe: Option<R>) -> std::thread::JoinHandle<Vec<u8>> {
    std::thread::spawn(move || {
        let mut bytes = Vec::new();
        if let Some(mut p) = pipe {
            let _ = p.read_to_end(&mut bytes);
        }
        bytes
    })
}

fn wait_limited(child: &mut Child, limit: Duration) -> std::io::Result<End> {
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait()? {
            return Ok(End::Exited(status));
        }
        if started.elapsed() >= limit {
            // The child's own process group (process_group(0) above): it
            // and whatever it started, so that no one keeps the pipes open.
            unsafe { libc::kill(-(child.id() as libc::pid_t), libc::SIGKILL) };
            let _ = child.kill();
            child.wait()?;
            return Ok(End::TimedOut(limit));
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// The last `call` a child traced.
pub(super) fn last_call(stderr: &str) -> Option<&str> {
    stderr.lines().rev().find_map(|l| l.strip_prefix("call "))
}

/// The call-table cell a child was in when it ended.
pub(super) struct OpenCell {
    /// Its number, counted from 0.
    pub(super) number: usize,
    /// Whether the table allows its call (also while the instance is being
    /// brought into the cell's state by allowed calls).
    pub(super) allowed: bool,
    /// "fmi2DoStep in Instantiated".
    pub(super) call: String,
}

/// The call-table cell a child was in when it ended (None: between cells,
/// or another probe).
pub(super) fn open_cell(stderr: &str) -> Option<OpenCell> {
    for line in stderr.lines().rev() {
        if line.starts_with("cell-end ") {
            return None;
        }
        if let Some(rest) = line.strip_prefix("cell ") {
            let mut words = rest.splitn(3, ' ');
            let number = words.next()?.parse().ok()?;
            let verdict = words.next()?;
            return Some(OpenCell {
                number,
                allowed: verdict != "not-allowed",
                call: words.next().unwrap_or_default().to_owned(),
            });
        }
    }
    None
}

/// The functions a child found missing when it called them (`missing NAME`).
pub(super) fn missing_called(stderr: &str) -> Option<&str> {
    stderr
        .lines()
        .rev()
        .find_map(|l| l.strip_prefix("missing "))
}

/// Whether the child's stderr is worth a progress line: only on a terminal.
pub(super) fn progress(line: &str) {
    use std::io::IsTerminal;
    if std::io::stderr().is_terminal() {
        eprintln!("{line}");
    }
}

/// "12.5 s".
pub(super) fn seconds(d: Duration) -> String {
    format!("{} s", d.as_secs_f64())
}

/// The program a child runs, `exe __check-probe PROBE FMU OPTIONS`.
pub(super) fn probe_command(exe: &Path, probe: &str, fmu: &Path, options: &str) -> Command {
    let mut child = Command::new(exe);
    child.arg("__check-probe").arg(probe).arg(fmu).arg(options);
    if let Some(root) = crate::importer::extraction_root() {
        // What a crashed child leaves is then removed with ours.
        child.env("TMPDIR", root);
    }
    child
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cell a child ended in decides the severity (FMI 2.0 2.1: the
    /// environment must not make a call the table does not allow).
    #[test]
    fn the_cell_a_child_ended_in_is_read_from_its_trace() {
        let forbidden = "cell 4 setup fmi2DoStep in Instantiated\ncall fmi2Instantiate\n\
                         cell 4 not-allowed fmi2DoStep in Instantiated\ncall fmi2DoStep\n";
        let c = open_cell(forbidden).unwrap();
        assert_eq!(
            (c.number, c.allowed, c.call.as_str()),
            (4, false, "fmi2DoStep in Instantiated")
        );
        assert_eq!(last_call(forbidden), Some("fmi2DoStep"));
        // Bringing the instance into the cell's state takes allowed calls only.
        let setup = "cell-end 3\ncell 4 setup fmi2DoStep in Terminated\ncall fmi2Terminate\n";
        assert!(open_cell(setup).unwrap().allowed);
        assert!(open_cell("cell 4 allowed f in S\ncell-end 4\ncall (none)\n").is_none());
        assert!(open_cell("call fmi2GetReal\n").is_none());
    }

    /// A child over its limit is killed, whatever it started (its group).
    #[test]
    fn a_child_over_its_limit_is_killed() {
        let mut command = Command::new("sh");
        command.args(["-c", "echo 'call fmi2DoStep' >&2; sleep 1000 & wait"]);
        let run = run_limited(command, Duration::from_millis(300)).unwrap();
        assert!(matches!(run.end, End::TimedOut(_)));
        assert_eq!(last_call(&run.stderr), Some("fmi2DoStep"));
    }
}
