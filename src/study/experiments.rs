//! placeholder
pub struct ExperimentSpec;
pub struct ExperimentOutcome;
pub fn list_experiments() -> Vec<String> { vec![] }
pub fn run_experiment(_n: &str, _o: &std::path::Path) -> anyhow::Result<ExperimentOutcome> { anyhow::bail!("todo") }
