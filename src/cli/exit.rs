//! Every exit code of `biped`, in one place, and the list `biped --help` prints
//! (docs/commands.md's table says the same; a test below checks that every code
//! is in the list).

/// Exit code: bad input (arguments, files, parameters).
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code: computed, but infeasible (no IK solution; a plan with violations).
pub const EXIT_INFEASIBLE: u8 = 3;
/// Exit code: an `[expect]` of the scenario did not hold (`crosscheck`: the
/// engines disagree, or a verdict is not converged or marginal).
pub const EXIT_EXPECTATION: u8 = 4;
/// Exit code: the simulation blew up (numerical failure).
pub const EXIT_NUMERICAL: u8 = 5;
/// Exit code: an I/O or environment failure (permission, disk full, read-only
/// folder, an output folder locked by another run), not the input's fault.
pub const EXIT_ENVIRONMENT: u8 = 6;
/// Exit code: an optional engine is missing: this build has no MuJoCo (the cargo
/// feature `mujoco`), or `--drake` finds no pydrake; the message says how to get it.
pub const EXIT_ENGINE_MISSING: u8 = 7;
/// Exit code: the run's controller failed (late, malformed or out-of-range reply, or it exited).
pub const EXIT_CONTROLLER: u8 = 8;

/// Exit code: a sweep stopped by Ctrl-C between rows (128 + SIGINT, as shells report it).
pub const EXIT_INTERRUPTED: u8 = 130;
/// Exit code: stdout or stderr was closed by its reader (128 + SIGPIPE, as a Unix
/// tool killed by the signal reports it); the program stops quietly.
pub const EXIT_BROKEN_PIPE: u8 = 141;

/// The text of `biped --help`'s exit-code list (and docs/commands.md's table).
pub const EXIT_CODES_HELP: &str = "Exit codes:\n  \
      0    done\n  \
      2    bad input: arguments, files, parameters, grids (the message names the file, field and value)\n  \
      3    computed but infeasible: no IK solution (ik), a plan with violations (plan)\n  \
      4    simulate: an [expect] of the scenario did not hold; crosscheck: the engines disagree, or a verdict\n       \
           is not converged (--convergence) or marginal (--probe)\n  \
      5    simulate, crosscheck: the simulation blew up (numerical failure)\n  \
      6    I/O or environment: a file or folder the system refuses (permission, disk full, read-only),\n       \
           an output folder locked by another sweep or robustness run, --spawn without a Rerun viewer (after writing the file)\n  \
      7    crosscheck, --engine mujoco|drake|both: this build has no MuJoCo (build with --features mujoco), or\n       \
           Drake is not installed (bash .ci/install-drake.sh; docs/crosscheck.md)\n  \
      8    simulate: the run's controller failed (late, malformed or out-of-range reply, or it exited); files kept up to there\n  \
      130  sweep, robustness: interrupted by Ctrl-C between rows (run the same command again to resume)\n  \
      141  stdout or stderr closed by its reader (broken pipe, e.g. `biped urdf | head -1`)\n\n\
      Without a command, `biped` simulates the thesis walk (scenarios/thesis-walk.toml) and prints the summary.";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_help_lists_every_exit_code() {
        for code in [
            EXIT_BAD_INPUT,
            EXIT_INFEASIBLE,
            EXIT_EXPECTATION,
            EXIT_NUMERICAL,
            EXIT_ENVIRONMENT,
            EXIT_ENGINE_MISSING,
            EXIT_CONTROLLER,
            EXIT_INTERRUPTED,
            EXIT_BROKEN_PIPE,
        ] {
            assert!(EXIT_CODES_HELP.contains(&format!("\n  {code:<4} ")), "biped --help lacks exit code {code}");
        }
    }
}
