#!/usr/bin/env bash
# Installs MuJoCo for the `mujoco` cargo feature (the MuJoCo engine behind
# biped_sim::engine::Engine, `biped crosscheck`, `--engine mujoco|both` and their
# tests): the shared library libmujoco.so of the release the `mujoco-rs` crate's
# bindings are generated for, taken from the `mujoco` wheel on PyPI (pip only
# downloads and unpacks it; no Python code of it is used). Nothing is fetched at
# run time.
#
# Prints, as its last line on stdout, the folder to use as both
#   MUJOCO_DYNAMIC_LINK_DIR (build time, read by mujoco-rs's build script) and
#   LD_LIBRARY_PATH         (run time, for the test and program binaries).
# Idempotent: does nothing when that folder already holds the library.
# Usage: export MUJOCO_DYNAMIC_LINK_DIR="$(bash .ci/install-mujoco.sh | tail -1)"
#        export LD_LIBRARY_PATH="$MUJOCO_DYNAMIC_LINK_DIR${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
#        cargo test --workspace --features mujoco
set -euo pipefail

MUJOCO_VERSION="3.17.0" # = mujoco-rs 7.0.0's "+mj-3.17.0"
PYTHON="${PYTHON:-python3}"
PREFIX="${BIPED_MUJOCO_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/biped-testbed/mujoco-$MUJOCO_VERSION}"
LIB="$PREFIX/lib"
SO="libmujoco.so.$MUJOCO_VERSION"

if [ ! -e "$LIB/$SO" ] || [ ! -e "$LIB/libmujoco.so" ]; then
    echo "installing libmujoco $MUJOCO_VERSION into $PREFIX (from the mujoco wheel)" >&2
    rm -rf "$PREFIX.part"
    "$PYTHON" -m pip install --quiet --disable-pip-version-check --root-user-action=ignore \
        --no-deps --target "$PREFIX.part/wheel" "mujoco==$MUJOCO_VERSION" >&2
    mkdir -p "$PREFIX.part/lib"
    found="$(find "$PREFIX.part/wheel" -name "$SO" -print -quit)"
    if [ -z "$found" ]; then
        echo "error: the mujoco $MUJOCO_VERSION wheel has no $SO" >&2
        exit 1
    fi
    # Relative links, so the folder can move as a whole.
    rel="${found#"$PREFIX.part/"}"
    ln -s "../$rel" "$PREFIX.part/lib/$SO"
    ln -s "$SO" "$PREFIX.part/lib/libmujoco.so"
    rm -rf "$PREFIX"
    mv "$PREFIX.part" "$PREFIX" # whole or not at all
fi
echo "libmujoco $MUJOCO_VERSION: $LIB" >&2
echo "$LIB"
