#!/usr/bin/env bash
# Create a site CA and one certificate per host for medgest's mutual-TLS links.
#
#   deploy/make-certs.sh [-o DIR] [-d DAYS] [--ca-cn NAME] HOST[:SAN,SAN...] ...
#
# DIR (default deploy/certs) gets ca.crt + ca.key (made once, reused after) and, per
# HOST, HOST.crt + HOST.key. The certificate's common name is HOST: that is the name
# the router's access control (deploy/hosts/router.toml, [transport.acl]) knows the
# host by. SANs are extra names the host is reached at (IP addresses or DNS names);
# the router's certificate needs the address the others connect to, because clients
# verify it (verify_name_on_connect). Keys are ECDSA P-256, PKCS#8, mode 600.
# Existing host files are kept unless --force is given. Needs only openssl.
#
# Example (the three hosts of deploy/hosts/):
#   deploy/make-certs.sh router:10.0.0.10,router.local robot-pepper1 gpu-pc
set -euo pipefail

out="$(dirname "$0")/certs"
days=825
ca_cn="medgest site CA"
force=0
hosts=()
usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    -o|--out) out="$2"; shift 2 ;;
    -d|--days) days="$2"; shift 2 ;;
    --ca-cn) ca_cn="$2"; shift 2 ;;
    --force) force=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "make-certs: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) hosts+=("$1"); shift ;;
  esac
done
if [ ${#hosts[@]} -eq 0 ]; then
  echo "make-certs: name at least one HOST (see --help)" >&2
  exit 2
fi
if ! [[ "$days" =~ ^[0-9]+$ ]] || [ "$days" -lt 1 ]; then
  echo "make-certs: --days must be a positive integer, got '$days'" >&2
  exit 2
fi
command -v openssl >/dev/null 2>&1 || { echo "make-certs: openssl is not installed" >&2; exit 1; }
mkdir -p "$out"
umask 077
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

if [ ! -f "$out/ca.crt" ] || [ ! -f "$out/ca.key" ]; then
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$out/ca.key" 2>/dev/null
  openssl req -x509 -new -key "$out/ca.key" -sha256 -days "$days" -subj "/CN=$ca_cn" \
    -addext "basicConstraints=critical,CA:TRUE,pathlen:0" \
    -addext "keyUsage=critical,keyCertSign,cRLSign" -out "$out/ca.crt"
  echo "make-certs: new site CA $out/ca.crt ($ca_cn)"
fi

for spec in "${hosts[@]}"; do
  name="${spec%%:*}"
  sans=""
  [ "$spec" != "$name" ] && sans="${spec#*:}"
  if ! [[ "$name" =~ ^[A-Za-z0-9][A-Za-z0-9._-]{0,62}$ ]]; then
    echo "make-certs: host name '$name' must be 1-63 of A-Z a-z 0-9 . _ -" >&2
    exit 2
  fi
  if [ -f "$out/$name.crt" ] && [ "$force" -eq 0 ]; then
    echo "make-certs: $out/$name.crt exists (kept; --force to replace)"
    continue
  fi
  alt="DNS:$name"
  IFS=',' read -r -a extra <<< "$sans"
  for s in "${extra[@]:-}"; do
    [ -z "$s" ] && continue
    if [[ "$s" =~ ^[0-9.]+$ || "$s" == *:* ]]; then alt="$alt,IP:$s"; else alt="$alt,DNS:$s"; fi
  done
  cat > "$tmp/ext.cnf" <<EOF
basicConstraints=critical,CA:FALSE
keyUsage=critical,digitalSignature,keyEncipherment
extendedKeyUsage=serverAuth,clientAuth
subjectAltName=$alt
EOF
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$out/$name.key" 2>/dev/null
  openssl req -new -key "$out/$name.key" -subj "/CN=$name" -out "$tmp/$name.csr"
  openssl x509 -req -in "$tmp/$name.csr" -CA "$out/ca.crt" -CAkey "$out/ca.key" \
    -CAcreateserial -CAserial "$tmp/ca.srl" -days "$days" -sha256 \
    -extfile "$tmp/ext.cnf" -out "$out/$name.crt" 2>/dev/null
  chmod 644 "$out/$name.crt"
  echo "make-certs: $out/$name.crt (CN=$name, $alt)"
done
chmod 644 "$out/ca.crt"
