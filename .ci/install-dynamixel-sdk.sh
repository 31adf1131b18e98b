#!/usr/bin/env bash
# Installs ROBOTIS's `dynamixel-sdk` Python package, the real host-side client
# the virtual bus is tested with (bus/tests/dynamixel_sdk.rs). Idempotent.
# Usage: bash .ci/install-dynamixel-sdk.sh   (the test calls it when the import fails)
set -euo pipefail

SDK_VERSION="4.1.0"
PYTHON="${PYTHON:-python3}"

installed="$("$PYTHON" -c 'import importlib.metadata as m; print(m.version("dynamixel-sdk"))' 2>/dev/null || true)"
if [ "$installed" = "$SDK_VERSION" ]; then
    echo "dynamixel-sdk $SDK_VERSION already installed"
    exit 0
fi
echo "installing dynamixel-sdk==$SDK_VERSION (found: ${installed:-none})"
pip_install() {
    "$PYTHON" -m pip install --quiet --disable-pip-version-check --root-user-action=ignore "$@" "dynamixel-sdk==$SDK_VERSION"
}
# A system Python that refuses site-wide installs (PEP 668) gets a user install.
pip_install || pip_install --user || pip_install --user --break-system-packages
"$PYTHON" -c 'import dynamixel_sdk' && echo "dynamixel-sdk $SDK_VERSION installed"
