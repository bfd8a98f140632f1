#!/usr/bin/env bash
# Run the whole demo in a network namespace that has nothing but loopback, to show
# that no audio, video or text can leave the machine: every model is local and every
# process talks over 127.0.0.1 only. Any attempt to reach out fails there.
#
#   deploy/privacy-check.sh [OUT_DIR] [DEMO ARGS...]     (default OUT_DIR ./privacy-out)
#
# Uses unshare -n as root, else unshare -rn (user namespaces). Writes OUT_DIR/
# interfaces.txt (what the namespace had) and the demo's results (summary.json...).
# Exits with the demo's status; 3 when no such namespace can be made here.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-privacy-out}"
[ $# -gt 0 ] && shift
[ -x .venv/bin/medgest ] || { echo "privacy-check: run deploy/setup.sh first" >&2; exit 2; }
command -v unshare >/dev/null 2>&1 || { echo "privacy-check: unshare (util-linux) is not installed" >&2; exit 3; }
if [ "$(id -u)" -eq 0 ]; then ns=(unshare -n); else ns=(unshare -rn); fi
if ! "${ns[@]}" true 2>/dev/null; then
  echo "privacy-check: this machine does not allow a private network namespace (${ns[*]})" >&2
  exit 3
fi
mkdir -p "$out"
out="$(cd "$out" && pwd)"
exec "${ns[@]}" bash -c '
  set -euo pipefail
  ip link set lo up
  ip -brief address > "$1/interfaces.txt"
  echo "privacy-check: network of the demo: $(cut -d" " -f1 "$1/interfaces.txt" | tr "\n" " ")"
  out="$1"; shift
  exec .venv/bin/medgest demo --out "$out" "$@"
' privacy-check "$out" "$@"
