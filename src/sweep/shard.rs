//! Shards: which variants (or samples) of a run this process owns, from `--shard
//! K/N` or a cluster's job-array environment.

use super::SweepError;

/// Which part of a sweep this process runs: variants `i` with `i % count == index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N` (0-based K).
    pub fn parse(spec: &str) -> Result<Shard, SweepError> {
        let err = |p: &str| SweepError::Shard { spec: spec.to_string(), problem: p.to_string() };
        let (k, n) = spec.split_once('/').ok_or_else(|| err("expected K/N, e.g. 0/4 (K counts from 0)"))?;
        let index: usize = k.trim().parse().map_err(|_| err("K is not a whole number"))?;
        let count: usize = n.trim().parse().map_err(|_| err("N is not a whole number"))?;
        if count == 0 || index >= count {
            return Err(err("expected 0 <= K < N"));
        }
        Ok(Shard { index, count })
    }

    /// From the environment of a Slurm job array (`SLURM_ARRAY_TASK_ID`, minus
    /// `SLURM_ARRAY_TASK_MIN` if set, over `SLURM_ARRAY_TASK_COUNT`) or a Kubernetes
    /// indexed Job (`JOB_COMPLETION_INDEX` over `count`, which Kubernetes does not
    /// export: give `--shard-count`). `None` when neither is set.
    pub fn from_env(get: impl Fn(&str) -> Option<String>, count: Option<usize>) -> Result<Option<Shard>, SweepError> {
        let num = |name: &str| -> Result<Option<usize>, SweepError> {
            get(name)
                .map(|v| {
                    v.trim().parse::<usize>().map_err(|_| SweepError::Shard {
                        spec: format!("{name}={v}"),
                        problem: "not a whole number".into(),
                    })
                })
                .transpose()
        };
        if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
            let min = num("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let n = match num("SLURM_ARRAY_TASK_COUNT")?.or(count) {
                Some(n) => n,
                None => {
                    return Err(SweepError::Shard {
                        spec: format!("SLURM_ARRAY_TASK_ID={id}"),
                        problem: "SLURM_ARRAY_TASK_COUNT is not set; give --shard-count".into(),
                    });
                }
            };
            return Shard::parse(&format!("{}/{n}", id.saturating_sub(min))).map(Some);
        }
        if let Some(idx) = num("JOB_COMPLETION_INDEX")? {
            let Some(n) = count else {
                return Err(SweepError::Shard {
                    spec: format!("JOB_COMPLETION_INDEX={idx}"),
                    problem: "a Kubernetes indexed Job needs --shard-count (the Job's completions)".into(),
                });
            };
            return Shard::parse(&format!("{idx}/{n}")).map(Some);
        }
        Ok(None)
    }

    /// Whether variant `i` is this shard's.
    pub fn owns(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_variants() {
        let shards: Vec<Shard> = (0..3).map(|k| Shard::parse(&format!("{k}/3")).unwrap()).collect();
        for i in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.owns(i)).count(), 1);
        }
        assert!(Shard::parse("3/3").is_err() && Shard::parse("1").is_err() && Shard::parse("0/0").is_err());
    }

    #[test]
    fn shard_from_slurm_and_kubernetes_environments() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| pairs.iter().find(|(n, _)| *n == k).map(|(_, v)| v.to_string())
        };
        let s = Shard::from_env(
            env(&[("SLURM_ARRAY_TASK_ID", "5"), ("SLURM_ARRAY_TASK_MIN", "1"), ("SLURM_ARRAY_TASK_COUNT", "8")]),
            None,
        )
        .unwrap()
        .unwrap();
        assert_eq!(s, Shard { index: 4, count: 8 });
        let k = Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "2")]), Some(4)).unwrap().unwrap();
        assert_eq!(k, Shard { index: 2, count: 4 });
        assert!(Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "2")]), None).is_err());
        assert_eq!(Shard::from_env(env(&[]), None).unwrap(), None);
    }
}
