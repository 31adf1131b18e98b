#!/usr/bin/env bash
# Installs Drake (pydrake, PyPI `drake` 1.51.1, the newest for Python 3.11)
# into a virtual environment of its own, for the third engine of
# `biped crosscheck --drake` (tools/drake/walk.py) and its tests. Optional for
# a newcomer: without it `--drake` says how to get it (exit 7) and the Drake
# tests say they were skipped.
#
# Prints, as its last line on stdout, the Python interpreter that has pydrake:
# export it as BIPED_DRAKE_PYTHON.
# Idempotent: does nothing when that interpreter already imports pydrake.
# Usage: export BIPED_DRAKE_PYTHON="$(bash .ci/install-drake.sh | tail -1)"
set -euo pipefail

DRAKE_VERSION="1.51.1"
PYTHON="${PYTHON:-python3}"
PREFIX="${BIPED_DRAKE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/biped-testbed/drake-$DRAKE_VERSION}"
PY="$PREFIX/bin/python"

if ! "$PY" -c "import pydrake.all" >/dev/null 2>&1; then
    echo "installing drake $DRAKE_VERSION into $PREFIX" >&2
    rm -rf "$PREFIX.part"
    "$PYTHON" -m venv "$PREFIX.part" >&2
    "$PREFIX.part/bin/python" -m pip install --quiet --disable-pip-version-check "drake==$DRAKE_VERSION" >&2
    rm -rf "$PREFIX"
    mv "$PREFIX.part" "$PREFIX" # whole or not at all
    # A venv records its own path: re-create it in place (the packages stay).
    "$PYTHON" -m venv "$PREFIX" >&2
    "$PY" -c "import pydrake.all" >&2
fi
echo "$PY"
