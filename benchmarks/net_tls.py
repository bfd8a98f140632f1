"""What mutual TLS adds to one hop, against plain TCP, on loopback.

    .venv/bin/python -m benchmarks.net_tls [--n 2000] [--size 1024] [--rounds 3] [--out FILE.json]

An echo process and this one are two zenoh peers on 127.0.0.1 (the echo listens,
this one connects), configured by common.bus exactly as a deployed host would be:
plain ``tcp/`` or ``tls/`` with the site's certificates (made by deploy/make-certs.sh
in a temporary folder), mTLS on. A ping of ``--size`` bytes goes out and the echo
sends it back; a hop is half a round trip. Rounds alternate TCP and TLS so both see
the same machine load. Prints one JSON object: per transport p50/p90/p99 of the hop
(microseconds) and the TLS - TCP difference of each; target: p99 difference <= 1 ms.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from apps.demo.procs import free_port
from benchmarks._report import emit
from common.bus import TransportConfig, zenoh_config
from common.secure import TlsFiles

REPO = Path(__file__).resolve().parent.parent

PING, PONG = "bench/net_tls/ping", "bench/net_tls/pong"


def transport(kind: str, port: int, certs: Path, name: str, listen: bool) -> TransportConfig:
    ep = [f"{kind}/127.0.0.1:{port}"]
    tls = (
        TlsFiles(ca=certs / "ca.crt", cert=certs / f"{name}.crt", key=certs / f"{name}.key") if kind == "tls" else None
    )
    return TransportConfig(mode="peer", listen=ep if listen else [], connect=[] if listen else ep, tls=tls)


def echo(kind: str, port: int, certs: Path) -> None:
    import zenoh

    with zenoh.open(zenoh_config(transport(kind, port, certs, "echo", listen=True))) as s:
        pub = s.declare_publisher(PONG, congestion_control=zenoh.CongestionControl.BLOCK, express=True)
        s.declare_subscriber(PING, lambda sample: pub.put(sample.payload))
        print("ready", flush=True)
        sys.stdin.read()  # until the parent closes stdin


def measure(kind: str, certs: Path, n: int, size: int, warmup: int = 200) -> np.ndarray:
    import zenoh

    port = free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "benchmarks.net_tls", "--echo", kind, str(port), str(certs)],
        cwd=REPO,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )
    assert proc.stdin is not None and proc.stdout is not None
    try:
        assert proc.stdout.readline().strip() == "ready"
        with zenoh.open(zenoh_config(transport(kind, port, certs, "bench", listen=False))) as s:
            got = threading.Event()
            s.declare_subscriber(PONG, lambda _sample: got.set())
            pub = s.declare_publisher(PING, congestion_control=zenoh.CongestionControl.BLOCK, express=True)
            payload = bytes(size)
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline:  # until the echo is matched and answers
                got.clear()
                pub.put(payload)
                if got.wait(0.2):
                    break
            else:
                raise RuntimeError(f"no echo over {kind}")
            hops = np.empty(n)
            for i in range(warmup + n):
                got.clear()
                t0 = time.perf_counter_ns()
                pub.put(payload)
                if not got.wait(5):
                    raise RuntimeError(f"lost ping {i} over {kind}")
                if i >= warmup:
                    hops[i - warmup] = (time.perf_counter_ns() - t0) / 2e3  # one hop, us
            return hops
    finally:
        proc.stdin.close()
        proc.wait(10)


def stats(a: np.ndarray) -> dict[str, float]:
    return {f"p{q}_us": round(float(np.percentile(a, q)), 1) for q in (50, 90, 99)} | {"n": int(a.size)}


def main() -> int:
    if len(sys.argv) > 1 and sys.argv[1] == "--echo":
        echo(sys.argv[2], int(sys.argv[3]), Path(sys.argv[4]))
        return 0
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=2000, help="pings per round")
    p.add_argument("--size", type=int, default=1024, help="payload bytes")
    p.add_argument("--rounds", type=int, default=3, help="rounds per transport (alternating)")
    p.add_argument("--out", default=None, help="also write the JSON here")
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        certs = Path(tmp)
        subprocess.run(
            [str(REPO / "deploy" / "make-certs.sh"), "-o", tmp, "echo:127.0.0.1", "bench:127.0.0.1"],
            check=True,
            capture_output=True,
        )
        samples: dict[str, list[np.ndarray]] = {"tcp": [], "tls": []}
        for _ in range(args.rounds):
            for kind in ("tcp", "tls"):
                samples[kind].append(measure(kind, certs, args.n, args.size))
    res: dict[str, Any] = {k: stats(np.concatenate(v)) for k, v in samples.items()}
    res["tls_minus_tcp"] = {q: round(res["tls"][q] - res["tcp"][q], 1) for q in ("p50_us", "p90_us", "p99_us")}
    res["target"] = "tls_minus_tcp.p99_us <= 1000"
    res["met"] = res["tls_minus_tcp"]["p99_us"] <= 1000
    res["setup"] = {
        "size": args.size,
        "rounds": args.rounds,
        "n_per_round": args.n,
        "hop": "half round trip",
        "mtls": True,
        "where": "two processes, zenoh peers on 127.0.0.1",
    }
    return emit(res, args.out)


if __name__ == "__main__":
    sys.exit(main())
