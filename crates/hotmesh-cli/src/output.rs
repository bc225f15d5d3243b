//! Every file and stream the CLI writes, and the exit codes.
//!
//! - Files are written to a temporary file in the target's own directory and renamed over the
//!   target only once complete, so a failed write (a full disk, a bad extension) never leaves a
//!   fragment and never destroys what was there. A missing parent directory is created, for
//!   every command alike. A target that exists and is not a regular file (`/dev/stdout`, a
//!   FIFO) is written in place: it cannot be renamed over.
//! - A closed stdout (`| head -1`) ends the process quietly with code 0; any other write error
//!   on stdout or stderr exits 2 with one line. Rust's `println!` panics on both; the panic
//!   hook turns exactly those panics into these exits.
//!
//! Exit codes: 0 success (or a closed pipe); 2 bad input, a usage error or an output that could
//! not be written; 3 a number that could not be vouched for at the precision asked.

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// Where `path` resolves to, whether or not it exists yet: the canonical path of a file that
/// exists, else its canonical directory and its name (a directory that does not exist yet is
/// taken as written, relative to the current one).
fn resolved(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let dir = parent.canonicalize().unwrap_or_else(|_| std::env::current_dir().unwrap_or_default().join(parent));
    path.file_name().map_or(dir.clone(), |name| dir.join(name))
}

/// Refuses (exit 2), before anything is written, a command whose outputs would overwrite its
/// input or one another: `outputs` are the (option, path) pairs the command will write.
pub fn distinct_outputs(input: &Path, outputs: &[(&str, Option<&Path>)]) -> Result<()> {
    let input_at = resolved(input);
    let mut seen: Vec<(&str, PathBuf)> = Vec::new();
    for &(option, path) in outputs {
        let Some(path) = path else { continue };
        let at = resolved(path);
        // A device (`/dev/stdout`, `/dev/null`) may be named twice: it is written in place.
        let device = std::fs::metadata(&at).is_ok_and(|m| !m.is_file() && !m.is_dir());
        if at == input_at && !device {
            anyhow::bail!("{option} {}: that is the input mesh; choose another file", path.display());
        }
        if let Some((other, _)) = seen.iter().find(|(_, p)| *p == at).filter(|_| !device) {
            anyhow::bail!("{option} {}: {other} writes there too; choose different files", path.display());
        }
        seen.push((option, at));
    }
    Ok(())
}

/// Exit code of a refused number ([`hotmesh::energy::Unvouched`]).
pub const EXIT_UNVOUCHED: u8 = 3;
/// Exit code of bad input, usage and write errors.
pub const EXIT_ERROR: u8 = 2;

/// Whether an error is a refused number: an energy the precision cannot vouch for, or a DEC
/// solve whose rigorous bound failed.
pub fn is_refusal(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<hotmesh::energy::Unvouched>() || matches!(c.downcast_ref::<hotmesh::dec::DecError>(), Some(hotmesh::dec::DecError::Unvouched { .. }))
    })
}

/// The exit code for a command's error.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if is_refusal(e) {
        EXIT_UNVOUCHED
    } else {
        EXIT_ERROR
    }
}

/// Installs the panic hook that ends on a closed pipe or a failed write to stdout/stderr
/// without a panic message or code 101.
pub fn install_stream_handling() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.starts_with("failed printing to std") {
            if message.contains("Broken pipe") || message.contains("os error 32") {
                std::process::exit(0);
            }
            if message.starts_with("failed printing to stdout") {
                use std::io::Write;
                // stderr may be broken too: nothing more to do then than to exit.
                let _ = writeln!(std::io::stderr(), "error: cannot write to stdout: {}", message.trim_start_matches("failed printing to stdout: "));
            }
            std::process::exit(EXIT_ERROR.into());
        }
        default(info);
    }));
}

/// The sibling files a writer produces for `path`: the Triangle format writes `.node` and `.ele`
/// together, everything else one file.
fn companions(path: &Path) -> Vec<PathBuf> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("node") | Some("ele") => vec![path.with_extension("node"), path.with_extension("ele")],
        _ => vec![path.to_path_buf()],
    }
}

/// A temporary name beside `path` with the same extension (writers pick the format from it).
fn temporary(path: &Path) -> PathBuf {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!(".{stem}.hotmesh-{}.{}", std::process::id(), ext.to_string_lossy()),
        None => format!(".{stem}.hotmesh-{}", std::process::id()),
    };
    path.with_file_name(name)
}

/// Writes `path` through `write`, which is given the path to write to: a temporary file beside
/// `path` (renamed over it on success, removed on failure), or `path` itself when it is a
/// special file. Creates missing parent directories.
pub fn write_atomic<T>(path: &Path, write: impl FnOnce(&Path) -> Result<T>) -> Result<T> {
    if path.as_os_str().is_empty() || path.file_name().is_none() {
        anyhow::bail!("{}: not a file name", path.display());
    }
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        return write(path).map_err(|e| naming_the_target(e, &[], &[path.to_path_buf()]));
    }
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).with_context(|| format!("{}: cannot create the directory", parent.display()))?;
    }
    let tmp = temporary(path);
    let targets = companions(path);
    let temps = companions(&tmp);
    let cleanup = || {
        for t in &temps {
            let _ = std::fs::remove_file(t);
        }
    };
    let value = match write(&tmp) {
        Ok(v) => v,
        Err(e) => {
            cleanup();
            return Err(naming_the_target(e, &temps, &targets));
        }
    };
    for (t, target) in temps.iter().zip(&targets) {
        if t.exists() {
            if let Err(e) = std::fs::rename(t, target) {
                cleanup();
                return Err(e).with_context(|| format!("{}: cannot write", target.display()));
            }
        }
    }
    Ok(value)
}

/// The error of a write to temporary files, with each temporary path in its message replaced by
/// the path the user named (the temporary files are gone by then). A refused number keeps its
/// type, for its exit code.
fn naming_the_target(e: anyhow::Error, temps: &[PathBuf], targets: &[PathBuf]) -> anyhow::Error {
    if is_refusal(&e) {
        return e;
    }
    let mut message = format!("{e:#}");
    for (t, target) in temps.iter().zip(targets) {
        message = message.replace(&t.display().to_string(), &target.display().to_string());
    }
    // A bare system error ("No space left on device") gets the path it was writing.
    if let Some(target) = targets.first().filter(|t| !message.contains(&t.display().to_string())) {
        message = format!("{}: cannot write: {message}", target.display());
    }
    anyhow::anyhow!(message)
}

/// Writes text to `path` atomically.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    write_atomic(path, |tmp| {
        std::fs::write(tmp, text).with_context(|| format!("{}: cannot write", path.display()))
    })
}

/// The largest picture `--size` allows, in pixels per side (a 8192² PNG takes about 200 MB).
pub const MAX_PICTURE_SIZE: u32 = 8192;

/// Checks that a picture's extension is one the plotters backends write.
pub fn picture_extension(path: &Path) -> Result<()> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") | Some("svg") => Ok(()),
        _ => anyhow::bail!("{}: a picture must be .png or .svg", path.display()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_keeps_the_old_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("keep.json");
        std::fs::write(&target, "old").unwrap();
        let r: Result<()> = write_atomic(&target, |tmp| {
            std::fs::write(tmp, "partial")?;
            anyhow::bail!("disk full")
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn node_and_ele_are_renamed_together_and_parents_created() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("new/sub/m.node");
        write_atomic(&target, |tmp| {
            std::fs::write(tmp.with_extension("node"), "n")?;
            std::fs::write(tmp.with_extension("ele"), "e")?;
            Ok(())
        })
        .unwrap();
        assert_eq!(std::fs::read_to_string(target.with_extension("ele")).unwrap(), "e");
        assert_eq!(std::fs::read_dir(target.parent().unwrap()).unwrap().count(), 2);
    }
}

/// `value` with its rigorous bound, `3.993e-4 (±2.1e-17)`; a bound that reaches the value's
/// size says only what is certain: `≤ 1.3e-13`.
pub fn vouched(value: f64, bound: f64) -> String {
    if bound < 0.5 * value.abs() {
        format!("{value:.3e} (±{})", hotmesh::energy::rounded_up(bound, 1))
    } else {
        format!("≤ {}", hotmesh::energy::rounded_up(value.abs() + bound, 1))
    }
}
