#!/usr/bin/env bash
# Install the systemd units of one host and enable its services.
#
#   deploy/systemd/install.sh --host-config FILE [--services "asr mimic motion"]
#                             [--user USER] [--dest DIR] [--no-enable]
#
# Renders medgest-router.service, medgest@.service and medgest.target with this
# checkout's path and FILE (a host file of deploy/hosts/), into DIR (default
# /etc/systemd/system), then (unless --no-enable) reloads systemd and enables the
# router and medgest@NAME for each service named (by default, those FILE has a
# table for). Start them with: systemctl start medgest.target
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
home="$(cd "$here/../.." && pwd)"
dest=/etc/systemd/system
user="$(id -un)"
config=""
services=""
enable=1
while [ $# -gt 0 ]; do
  case "$1" in
    --host-config) config="$2"; shift 2 ;;
    --services) services="$2"; shift 2 ;;
    --user) user="$2"; shift 2 ;;
    --dest) dest="$2"; shift 2 ;;
    --no-enable) enable=0; shift ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "install: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$config" ] || { echo "install: --host-config FILE is required" >&2; exit 2; }
[ -f "$config" ] || { echo "install: host config $config does not exist" >&2; exit 2; }
config="$(cd "$(dirname "$config")" && pwd)/$(basename "$config")"
if [ -z "$services" ]; then
  for s in asr gsd mimic sgen motion; do
    grep -q "^\[$s\]" "$config" && services="$services $s"
  done
fi
for s in $services; do
  case "$s" in asr|gsd|mimic|sgen|motion) ;; *) echo "install: unknown service $s" >&2; exit 2 ;; esac
done
mkdir -p "$dest"
render() {
  sed -e "s|@MEDGEST_HOME@|$home|g" -e "s|@HOST_CONFIG@|$config|g" -e "s|@USER@|$user|g" "$1" > "$2"
}
render "$here/medgest-router.service.in" "$dest/medgest-router.service"
render "$here/medgest@.service.in" "$dest/medgest@.service"
cp "$here/medgest.target" "$dest/medgest.target"
echo "install: units in $dest (home $home, host config $config, user $user)"
if [ "$enable" -eq 1 ]; then
  systemctl daemon-reload
  systemctl enable medgest-router.service medgest.target
  for s in $services; do systemctl enable "medgest@$s.service"; done
  echo "install: enabled medgest-router${services:+ and medgest@{${services# }}}; start with: systemctl start medgest.target"
else
  echo "install: services for this host:${services:- (none)}"
fi
