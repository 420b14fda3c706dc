#!/usr/bin/env bash
# Installs Fast Downward (up-fast-downward, with unified-planning) and pyperplan from PyPI
# in a virtual environment, then runs hipawo and them on the same exported tasks.
# Usage: benches/peers/run.sh [--reps N] [--timeout S] [--out FILE]
set -euo pipefail
cd "$(dirname "$0")/../.."
VENV=${VENV:-target/peers-venv}
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install -q -r benches/peers/requirements.txt
fi
cargo build --release -q -p hipawo-cli
cargo build --release -q -p xtask
"$VENV/bin/python" benches/peers/peers.py --hipawo "$PWD/target/release/hipawo" --xtask "$PWD/target/release/xtask" "$@"
