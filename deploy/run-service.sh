#!/usr/bin/env bash
# Start one medgest process of this host with the host's configuration.
#
#   deploy/run-service.sh NAME --host-config FILE [EXTRA ARGS...]
#
# NAME: asr | gsd | mimic | sgen | motion (runs python -m services.NAME --settings FILE),
# or router (the Python-hosted zenoh router: python -m apps router --settings FILE,
# with the endpoints, TLS, access control and lease of FILE's [router] table).
# FILE is a host file of deploy/hosts/: TOML with [transport] for the services,
# [router] for this host's router and a table per service. EXTRA ARGS go to the process (--set FIELD=VALUE,
# --log-level DEBUG). The process is exec'd, so systemd (deploy/systemd/) sees and
# signals it directly. MEDGEST_PYTHON overrides the interpreter (default .venv).
set -euo pipefail
usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; }
repo="$(cd "$(dirname "$0")/.." && pwd)"
name="${1:-}"
[ $# -gt 0 ] && shift
case "$name" in -h|--help) usage; exit 0 ;; "") usage >&2; exit 2 ;; esac

config=""
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --host-config) [ $# -ge 2 ] || { echo "run-service: --host-config needs a FILE" >&2; exit 2; }
                   config="$2"; shift 2 ;;
    --host-config=*) config="${1#*=}"; shift ;;
    *) extra+=("$1"); shift ;;
  esac
done
if [ -z "$config" ]; then
  echo "run-service: --host-config FILE is required (see deploy/hosts/)" >&2
  exit 2
fi
if [ ! -f "$config" ]; then
  echo "run-service: host config $config does not exist" >&2
  exit 2
fi
config="$(cd "$(dirname "$config")" && pwd)/$(basename "$config")"
py="${MEDGEST_PYTHON:-$repo/.venv/bin/python}"
if [ ! -x "$py" ]; then
  echo "run-service: no Python at $py (run deploy/setup.sh, or set MEDGEST_PYTHON)" >&2
  exit 2
fi
cd "$repo"
export PYTHONUNBUFFERED=1

case "$name" in
  asr|gsd|mimic|sgen|motion)
    exec "$py" -m "services.$name" --settings "$config" ${extra[@]+"${extra[@]}"} ;;
  router)
    # the host file's [router] table: endpoints, TLS, access control, lease
    exec "$py" -m apps router --settings "$config" ${extra[@]+"${extra[@]}"} ;;
  *)
    echo "run-service: unknown service '$name'; accepted: asr, gsd, mimic, sgen, motion, router" >&2
    exit 2 ;;
esac
