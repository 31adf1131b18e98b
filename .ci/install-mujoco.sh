#!/usr/bin/env bash
# Installs MuJoCo for `biped crosscheck` and the MuJoCo tests (tests/mujoco_*.rs,
# tests/cli_crosscheck.rs): the `mujoco` Python package (a binary wheel, with its
# engine in `mujoco-core`; nothing is downloaded at run time), pinned to the release
# the runner tools/mujoco/walk.py is checked against.
# Idempotent: does nothing when the right version is already installed.
# Usage: bash .ci/install-mujoco.sh   (CI calls it from .ci/run; developers may too)
set -euo pipefail

MUJOCO_VERSION="4.1.0"
PYTHON="${PYTHON:-python3}"

installed="$("$PYTHON" -c 'import mujoco; print(mujoco.__version__)' 2>/dev/null || true)"
if [ "$installed" = "$MUJOCO_VERSION" ]; then
    echo "mujoco $MUJOCO_VERSION already installed for $PYTHON"
    exit 0
fi

echo "installing mujoco==$MUJOCO_VERSION (found: ${installed:-none})"
pip_install() {
    "$PYTHON" -m pip install --quiet --disable-pip-version-check --root-user-action=ignore "$@" "mujoco==$MUJOCO_VERSION"
}
# A system Python that refuses site-wide installs (PEP 668) gets a user install.
pip_install || pip_install --user || pip_install --user --break-system-packages

got="$("$PYTHON" -c 'import mujoco; print(mujoco.__version__)')"
if [ "$got" != "$MUJOCO_VERSION" ]; then
    echo "error: installed mujoco, but $PYTHON imports version $got, not $MUJOCO_VERSION" >&2
    exit 1
fi
echo "mujoco: $got for $PYTHON"
