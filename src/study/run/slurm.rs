//! Slurm job scripts for a sweep: a job array in which task K runs shard K/N with `--resume`
//! (so a requeued or restarted task carries on), and a merge job meant to depend on the array
//! with `--dependency=afterok:`. Only the text is made here; the CLI submits it.

use std::path::Path;

/// What the scripts need to know.
#[derive(Debug, Clone)]
pub struct SlurmJob<'a> {
    /// Sweep name (job names).
    pub name: &'a str,
    /// The tipoff executable the tasks run.
    pub tipoff: &'a Path,
    /// The spec file.
    pub spec: &'a Path,
    /// The results directory.
    pub dir: &'a Path,
    /// Array tasks (shards).
    pub tasks: u64,
    /// CPUs per task.
    pub cpus_per_task: u32,
    /// Wall-time limit per task, HH:MM:SS.
    pub time: Option<&'a str>,
    /// Partition.
    pub partition: Option<&'a str>,
    /// The grid-size cap the sweep was planned with.
    pub max_points: u64,
}

/// Quotes a string for a POSIX shell.
pub fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn header(job: &SlurmJob, name: &str, output: &str) -> String {
    let mut h = format!(
        "#!/bin/bash\n#SBATCH --job-name={name}\n#SBATCH --output={}\n#SBATCH --open-mode=append\n",
        job.dir.join(output).display()
    );
    if let Some(p) = job.partition {
        h += &format!("#SBATCH --partition={p}\n");
    }
    if let Some(t) = job.time {
        h += &format!("#SBATCH --time={t}\n");
    }
    h
}

/// The job-array script.
pub fn array_script(job: &SlurmJob) -> String {
    let q = |p: &Path| shell_quote(&p.display().to_string());
    let mut s = header(job, &format!("tipoff-{}", job.name), "slurm-%A_%a.out");
    s += &format!(
        "#SBATCH --array=0-{}\n#SBATCH --cpus-per-task={}\n#SBATCH --requeue\n",
        job.tasks - 1,
        job.cpus_per_task
    );
    s += &format!(
        "# tipoff sweep `{name}` as {n} array tasks: task K runs shard K/{n} of the grid into\n\
         # {dir}/shard-K-of-{n}/. Each task keeps the rows it already finished (--resume), so a\n\
         # requeued, restarted or resubmitted task (sbatch --array=K this-script) carries on where\n\
         # it stopped. The merge job joins the shards once every task has succeeded.\n",
        name = job.name,
        n = job.tasks,
        dir = job.dir.display()
    );
    s += "set -euo pipefail\n";
    s += &format!(
        "exec {} sweep {} --out {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\" --threads \"${{SLURM_CPUS_PER_TASK:-1}}\" --resume --quiet --max-points {}\n",
        q(job.tipoff),
        q(job.spec),
        q(job.dir),
        job.tasks,
        job.max_points
    );
    s
}

/// The merge script (submit with `--dependency=afterok:<array job id>`).
pub fn merge_script(job: &SlurmJob) -> String {
    let mut s = header(
        job,
        &format!("tipoff-{}-merge", job.name),
        "slurm-merge-%j.out",
    );
    s += "#SBATCH --cpus-per-task=1\n";
    s += &format!(
        "# Joins {dir}/shard-K-of-{n}/ into {dir}/results.csv and sweep.json, identical to an\n\
         # unsharded run, and draws the charts. It refuses, naming them, missing or unfinished shards.\n",
        dir = job.dir.display(),
        n = job.tasks
    );
    s += "set -euo pipefail\n";
    s += &format!(
        "exec {} merge {}\n",
        shell_quote(&job.tipoff.display().to_string()),
        shell_quote(&job.dir.display().to_string())
    );
    s
}

/// Parses HH:MM:SS (or MM:SS, or D-HH:MM:SS) into seconds.
pub fn parse_duration(text: &str) -> Result<f64, String> {
    let bad = || format!("{text}: expected a duration HH:MM:SS, e.g. 01:30:00");
    let (days, rest) = match text.split_once('-') {
        Some((d, r)) => (d.parse::<f64>().map_err(|_| bad())?, r),
        None => (0.0, text),
    };
    let parts: Vec<f64> = rest
        .split(':')
        .map(|p| p.parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    let secs = match parts[..] {
        [h, m, s] => h * 3600.0 + m * 60.0 + s,
        [m, s] => m * 60.0 + s,
        _ => return Err(bad()),
    };
    let total = days * 86400.0 + secs;
    if total > 0.0 && total.is_finite() && parts.iter().all(|p| *p >= 0.0) {
        Ok(total)
    } else {
        Err(bad())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scripts_run_shards_with_resume_and_slurm_threads() {
        let job = SlurmJob {
            name: "g",
            tipoff: Path::new("/opt/tipoff"),
            spec: Path::new("/w/s p.json"),
            dir: Path::new("/w/results/g"),
            tasks: 4,
            cpus_per_task: 8,
            time: Some("01:00:00"),
            partition: Some("short"),
            max_points: 100,
        };
        let a = array_script(&job);
        assert!(a.contains("#SBATCH --array=0-3\n"));
        assert!(a.contains("#SBATCH --cpus-per-task=8\n"));
        assert!(a.contains("#SBATCH --partition=short\n#SBATCH --time=01:00:00\n"));
        assert!(a.contains(
            "--shard \"${SLURM_ARRAY_TASK_ID}/4\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" --resume"
        ));
        assert!(a.contains("'/w/s p.json'"));
        let m = merge_script(&job);
        assert!(m.contains("exec '/opt/tipoff' merge '/w/results/g'\n"));
    }

    #[test]
    fn durations() {
        assert_eq!(parse_duration("01:30:00"), Ok(5400.0));
        assert_eq!(parse_duration("2-00:00:00"), Ok(172800.0));
        assert_eq!(parse_duration("10:00"), Ok(600.0));
        assert!(parse_duration("soon").is_err());
        assert!(parse_duration("00:00:00").is_err());
    }
}
