//! `regular` and `check`: waits for the regular-triangulation module.

use anyhow::Result;
use std::path::Path;

pub fn cmd_regular(_points: &Path, _output: &Path, _json: bool) -> Result<()> {
    anyhow::bail!("`regular` is not available in this build")
}

pub fn cmd_check(_mesh: &Path, _json: bool) -> Result<()> {
    anyhow::bail!("`check` is not available in this build")
}
