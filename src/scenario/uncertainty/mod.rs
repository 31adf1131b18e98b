//! `[uncertainty]` and `[perturbation]` in scenario files: what is not known
//! about the physical robot, and one draw of it.
//!
//! `[uncertainty]` gives, per parameter, a distribution with bounds, in the
//! units its key names. A key of several components (per link, per servo, per
//! joint) draws each component independently from the same distribution.
//!
//! ```toml
//! [uncertainty]
//! torso_mass_scale = { dist = "normal", mean = 1.0, sd = 0.03, min = 0.9, max = 1.1 }
//! com_offset_mm = { min = -3.0, max = 3.0 }              # dist = "uniform" is the default
//! compliance_slope = { dist = "choice", values = [16, 32] }
//! floor_tilt_deg = { min = 0.0, max = 1.0 }              # direction: uniform 0-360 deg
//! ```
//!
//! A normal distribution is truncated to `[min, max]` (rejection sampling;
//! `min <= mean <= max`). `min == max` is that value exactly, no draw.
//!
//! `[perturbation]` holds one draw: the same keys with values (a number, or an
//! array of one per component), applied to the physics robot and world only;
//! the planner keeps the nominal robot. `biped robustness` writes the worst
//! sample as a scenario with its `[perturbation]` (`worst.toml`), which
//! `biped simulate` replays.
//!
//! Keys ([`KEYS`]; components in [`Shape`] order):
//!
//! | key | components | unit, range |
//! |---|---|---|
//! | `torso_mass_scale` | 1 | factor on the torso's mass and inertia, (0, 10] |
//! | `link_mass_scale` | 12 leg links | factor on mass and inertia, (0, 10] |
//! | `inertia_scale` | torso + 12 links | further factor on the inertia tensor, (0, 10] |
//! | `com_offset_mm` | torso + 12 links, x y z | offset of the centre of mass in the link frame, mm, at most 50 |
//! | `friction` | 1 | ground friction coefficient, [0, 10] |
//! | `compliance_slope` | 12 servos | register (both directions), whole 1..=254 |
//! | `backlash_deg` | 12 servos | full width, deg, [0, 10] |
//! | `armature_kg_m2` | 12 servos | reflected rotor inertia, kg m^2, [0, 1] |
//! | `gear_friction_nm` | 12 servos | Coulomb gear friction, N m, [0, 3.6] |
//! | `latency_ms` | 1 | bus latency, ms, [0, 1000] |
//! | `floor_tilt_deg` | 1 | floor slope, deg, [0, 28] |
//! | `floor_tilt_direction_deg` | 1 | where the floor falls to (yaw from +x), deg; uniform 0-360 when only the tilt is given |
//! | `start_pose_error_deg` | 12 joints | added to the plan's first pose, deg, at most 28 |
//! | `push_impulse_n_s` | 1 | a horizontal push on the torso, N s, [0, 100] (needs `push_t_s`) |
//! | `push_t_s` | 1 | when, s after the walk starts, >= 0 |
//! | `push_direction_deg` | 1 | push direction (yaw from +x), deg; uniform 0-360 when only the impulse is given |
//!
//! Where what is:
//!
//! | module | holds |
//! |---|---|
//! | `keys` | the keys: names, components, ranges, units; the rules both tables share |
//! | `dist` | one distribution: as written, validated, one draw |
//! | `sampling` | the `[uncertainty]` table validated; sample `i` of it |
//! | `perturbation` | the `[perturbation]` table: written from a draw, validated, applied to the robot and the `SimConfig` |
//! | `file` | `--uncertainty FILE`: another file's `[uncertainty]` used for this scenario |

mod dist;
mod file;
mod keys;
mod perturbation;
mod sampling;

pub use dist::{Dist, DistToml};
pub use file::{uncertainty_file, use_uncertainty_file};
pub use keys::{KEYS, Key, Shape, key};
pub use perturbation::{Perturbation, perturbation_table, resolve_perturbation};
pub use sampling::{Uncertainty, resolve_uncertainty};

use crate::scenario::ScenarioError;

fn invalid(origin: &str, field: String, value: String, expected: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid { path: origin.to_string(), field, value, expected: expected.into() }
}
