"""Test side of the multi-host tests: a Lan of namespaces with a TLS router and
agents (tests/deploy/agent.py) or real services in the host namespaces."""
from __future__ import annotations

import json
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any, Callable

from common.netns import Lan

REPO = Path(__file__).resolve().parents[2]
PORT = 7447


class Agent:
    """A running agent: send commands, wait for events."""

    def __init__(self, proc: subprocess.Popen, name: str):
        self.proc, self.name = proc, name
        self.events: list[dict] = []
        self.log: list[str] = []
        self._cv = threading.Condition()
        threading.Thread(target=self._read, daemon=True).start()
        threading.Thread(target=self._read_err, daemon=True).start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            try:
                ev = json.loads(line)
            except json.JSONDecodeError:
                continue
            with self._cv:
                self.events.append(ev)
                self._cv.notify_all()

    def _read_err(self) -> None:
        for line in self.proc.stderr:
            self.log.append(line.rstrip())

    def send(self, op: str, **kw: Any) -> None:
        self.proc.stdin.write(json.dumps({"op": op, **kw}) + "\n")
        self.proc.stdin.flush()

    def wait(self, pred: Callable[[list[dict]], Any], timeout: float = 10.0) -> Any:
        with self._cv:
            result = None

            def check() -> bool:
                nonlocal result
                result = pred(self.events)
                return bool(result) or self.proc.poll() is not None

            self._cv.wait_for(check, timeout)
            return result

    def wait_ev(self, ev: str, timeout: float = 10.0, after: int = 0) -> dict | None:
        return self.wait(lambda evs: next((e for e in evs[after:] if e.get("ev") == ev), None), timeout)

    def ask(self, op: str, ev: str, timeout: float = 10.0, **kw: Any) -> dict | None:
        n = len(self.events)
        self.send(op, **kw)
        return self.wait_ev(ev, timeout, after=n)

    def received(self, stream: str) -> list:
        with self._cv:
            return [e["id"] for e in self.events if e.get("ev") == "recv" and e["stream"] == stream]

    def counters(self) -> dict[str, int]:
        ev = self.ask("counters", "counters")
        return ev["counters"] if ev else {}

    def tail(self) -> str:
        return "\n".join(self.log[-20:])


def host_file(folder: Path, name: str, transport: dict[str, Any], extra: str = "") -> Path:
    """A host TOML with a [transport] table (and nested tables) plus raw ``extra``."""
    lines = ["[transport]"]
    nested = {k: v for k, v in transport.items() if isinstance(v, dict)}
    for k, v in transport.items():
        if k not in nested:
            lines.append(f"{k} = {json.dumps(v)}")
    for table, values in nested.items():
        lines.append(f"[transport.{table}]")
        for k, v in values.items():
            key = json.dumps(k) if not k.replace("_", "").isalnum() else k
            lines.append(f"{key} = " + (json.dumps(v) if not isinstance(v, dict) else
                                         "{ " + ", ".join(f"{a} = {json.dumps(b)}" for a, b in v.items()) + " }"))
    path = folder / f"{name}.toml"
    path.write_text("\n".join(lines) + "\n" + extra)
    return path


class SecureLan:
    """A router namespace running deploy/run-service.sh router with TLS + ACL, and
    hosts whose agents connect to it with their own certificates."""

    def __init__(self, lan: Lan, certs: Path, folder: Path, acl: dict[str, dict], lease_ms: int = 3000):
        self.lan, self.certs, self.folder, self.lease_ms = lan, certs, folder, lease_ms
        self.acl = acl
        self.router: subprocess.Popen | None = None
        self.agents: list[Agent] = []

    def tls(self, name: str) -> dict[str, str]:
        return {"ca": str(self.certs / "ca.crt"), "cert": str(self.certs / f"{name}.crt"),
                "key": str(self.certs / f"{name}.key")}

    def start_router(self, timeout: float = 20.0) -> None:
        listen = [f"tls/{h.gateway}:{PORT}" for h in self.lan.hosts.values()]
        cfg = host_file(self.folder, "router", {"mode": "router", "listen": listen, "lease_ms": self.lease_ms,
                                                "tls": self.tls("router"), "acl": self.acl})
        self.router = self.lan.popen("router", [str(REPO / "deploy" / "run-service.sh"), "router",
                                                "--host-config", str(cfg)],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        # up when its port answers from a host namespace
        host = next(iter(self.lan.hosts.values()))
        probe = ("import socket,sys,time\nd=time.time()+float(sys.argv[3])\n"
                 "while time.time()<d:\n try:\n  socket.create_connection((sys.argv[1],int(sys.argv[2])),0.2).close();"
                 "sys.exit(0)\n except OSError: time.sleep(0.05)\nsys.exit(1)")
        r = self.lan.run(host.name, [sys.executable, "-c", probe, host.gateway, str(PORT), str(timeout)],
                         timeout=timeout + 5)
        if r.returncode != 0:
            raise RuntimeError(f"router did not come up: {self.router.stderr.read() if self.router.poll() else ''}")

    def host_config(self, name: str, cert: str, robot: str = "pepper1", **transport: Any) -> Path:
        h = self.lan.hosts[name]
        t = {"mode": "client", "connect": [f"tls/{h.gateway}:{PORT}"], "robot": robot,
             "lease_ms": self.lease_ms, "reconnect_max_ms": 200, **transport, "tls": self.tls(cert)}
        return host_file(self.folder, f"{name}-{cert}", t)

    def agent(self, name: str, config: Path | None = None, cert: str | None = None, robot: str = "pepper1",
              ready_timeout: float = 20.0, flags: list[str] | None = None) -> Agent:
        config = config or self.host_config(name, cert or name, robot)
        argv = [sys.executable, "-m", "tests.deploy.agent", "--settings", str(config), "--name", name,
                *(flags or [])]
        proc = self.lan.popen(name, argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, cwd=REPO, bufsize=1)
        a = Agent(proc, name)
        self.agents.append(a)
        ev = a.wait(lambda evs: next((e for e in evs if e["ev"] in ("ready", "error")), None), ready_timeout)
        if ev is None or ev["ev"] != "ready":
            raise RuntimeError(f"agent {name} did not start: {ev} {a.tail()}")
        return a

    def stop_agents(self) -> None:
        for a in self.agents:
            if a.proc.poll() is None:
                try:
                    a.send("quit")
                except (BrokenPipeError, OSError):
                    pass
            self.lan.stop(a.proc)
        self.agents.clear()

    def wait_until(self, cond: Callable[[], bool], timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if cond():
                return True
            time.sleep(0.02)
        return cond()
