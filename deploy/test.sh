#!/usr/bin/env bash
# Set up (if needed) and run the whole test suite, slow cases included.
# Extra arguments go to pytest (e.g. deploy/test.sh tests/common -x).
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/setup.sh
exec .venv/bin/python -m pytest -q -p no:cacheprovider "$@"
