//! The `[uncertainty]` table validated ([`Uncertainty`]: each given key with
//! its distribution, in [`KEYS`] order) and sample `i` of it: every key draws
//! from its own generator seeded from (seed, i, key name), so a sample depends
//! only on `(seed, i)` and adding a key leaves the others' draws alone.

use super::dist::{Dist, DistToml, resolve_dist};
use super::keys::{IMPLIED, KEYS, Key, check_pairs, key, unknown_key};
use crate::scenario::ScenarioError;
use biped_sim::ServoModel;
use rand::SeedableRng as _;
use std::collections::BTreeMap;

/// The `[uncertainty]` table validated: each given key with its distribution, in [`KEYS`] order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Uncertainty {
    /// (key, distribution), [`KEYS`] order; implied directions included.
    pub params: Vec<(&'static Key, Dist)>,
}

/// Validates an `[uncertainty]` table; `servo` is the scenario's resolved servo model.
pub fn resolve_uncertainty(
    origin: &str,
    table: &BTreeMap<String, DistToml>,
    servo: &ServoModel,
) -> Result<Uncertainty, ScenarioError> {
    for name in table.keys() {
        if key(name).is_none() {
            return Err(unknown_key(origin, "uncertainty", name));
        }
    }
    check_pairs(origin, "uncertainty", &|n| table.contains_key(n), servo)?;
    let mut params = Vec::new();
    for k in KEYS {
        if let Some(d) = table.get(k.name) {
            params.push((k, resolve_dist(origin, k, d)?));
        } else if let Some((magnitude, _)) = IMPLIED.iter().find(|(_, direction)| *direction == k.name)
            && table.contains_key(*magnitude)
        {
            params.push((k, Dist::Uniform { min: 0.0, max: 360.0 }));
        }
    }
    Ok(Uncertainty { params })
}

/// splitmix64's finaliser: a well-mixed 64-bit hash of a 64-bit value.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// FNV-1a of a key name (stable across builds and platforms, unlike std's hasher).
fn fnv(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

impl Uncertainty {
    /// Whether no key is given.
    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// The parameter columns of a row: every component of every key, in order.
    pub fn columns(&self) -> Vec<String> {
        self.params.iter().flat_map(|(k, _)| k.shape.labels(k.name)).collect()
    }

    /// Sample `i`'s values (key's units), one `Vec` per key. Depends only on
    /// `(seed, i)` and the key's distribution: each key draws from its own
    /// generator, seeded from a hash of (seed, i, key name), so adding or
    /// removing one key leaves the others' draws alone.
    pub fn sample(&self, seed: u64, i: u64) -> Vec<(&'static Key, Vec<f64>)> {
        self.params
            .iter()
            .map(|(k, d)| {
                let mut rng = rand::rngs::StdRng::seed_from_u64(mix(mix(seed) ^ mix(i).rotate_left(17) ^ fnv(k.name)));
                (*k, (0..k.shape.len()).map(|_| d.sample(&mut rng)).collect())
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dist(text: &str) -> BTreeMap<String, DistToml> {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn bad_tables_name_the_key() {
        let dx = ServoModel::default();
        for (text, needle) in [
            ("frixion = { min = 0.1, max = 0.2 }", "uncertainty.frixion"),
            ("friction = { min = 0.5, max = 0.2 }", "uncertainty.friction.max = 0.2"),
            ("friction = { min = -0.5, max = 0.2 }", "uncertainty.friction.min = -0.5"),
            ("friction = { min = 0.1 }", "uncertainty.friction.max"),
            (
                "friction = { dist = \"normal\", min = 0.1, max = 0.3, mean = 0.5, sd = 0.1 }",
                "uncertainty.friction.mean = 0.5",
            ),
            (
                "friction = { dist = \"normal\", min = 0.1, max = 0.3, mean = 0.2, sd = -1 }",
                "uncertainty.friction.sd = -1",
            ),
            ("friction = { dist = \"beta\", min = 0.1, max = 0.3 }", "uncertainty.friction.dist"),
            (
                "compliance_slope = { dist = \"choice\", values = [16, 300] }",
                "uncertainty.compliance_slope.values[1] = 300",
            ),
            (
                "compliance_slope = { dist = \"choice\", values = [16.5] }",
                "uncertainty.compliance_slope.values[0] = 16.5",
            ),
            ("push_t_s = { min = 1, max = 2 }", "push_impulse_n_s"),
            ("friction = { min = 0.1, max = 0.2, mena = 1 }", "mena"),
        ] {
            let e = toml::from_str::<BTreeMap<String, DistToml>>(text)
                .map_err(|e| e.to_string())
                .and_then(|t| resolve_uncertainty("u.toml", &t, &dx).map_err(|e| e.to_string()))
                .unwrap_err();
            assert!(e.contains(needle), "`{text}` gave `{e}`");
        }
        let e = resolve_uncertainty("u.toml", &dist("backlash_deg = { min = 0, max = 1 }"), &ServoModel::ideal())
            .unwrap_err()
            .to_string();
        assert!(e.contains("uncertainty.backlash_deg") && e.contains("dx117"), "{e}");
    }

    #[test]
    fn samples_depend_on_seed_and_index_only_and_stay_in_bounds() {
        let u = resolve_uncertainty(
            "u.toml",
            &dist("friction = { min = 0.2, max = 0.9 }\nbacklash_deg = { dist = \"normal\", mean = 0.3, sd = 0.2, min = 0.1, max = 0.5 }\nfloor_tilt_deg = { min = 1, max = 1 }"),
            &ServoModel::default(),
        )
        .unwrap();
        // The implied direction is a parameter too.
        assert_eq!(
            u.params.iter().map(|(k, _)| k.name).collect::<Vec<_>>(),
            ["friction", "backlash_deg", "floor_tilt_deg", "floor_tilt_direction_deg"]
        );
        assert_eq!(u.sample(7, 3), u.sample(7, 3));
        assert_ne!(u.sample(7, 3), u.sample(7, 4));
        assert_ne!(u.sample(7, 3), u.sample(8, 3));
        let mut mean = 0.0;
        for i in 0..2000 {
            let s = u.sample(1, i);
            assert!((0.2..=0.9).contains(&s[0].1[0]));
            assert!(s[1].1.iter().all(|x| (0.1..=0.5).contains(x)));
            assert_eq!(s[2].1[0], 1.0);
            mean += s[0].1[0] / 2000.0;
        }
        // Uniform on [0.2, 0.9]: mean 0.55, sd of the mean 0.2 / sqrt(2000) = 0.0045.
        assert!((mean - 0.55).abs() < 0.02, "mean {mean}");
        // A key's draws do not depend on the other keys.
        let only = resolve_uncertainty("u.toml", &dist("friction = { min = 0.2, max = 0.9 }"), &ServoModel::default())
            .unwrap();
        assert_eq!(only.sample(7, 3)[0], u.sample(7, 3)[0]);
    }
}
