"""Test side of the multi-host tests: a Lan of namespaces with a TLS router and
agents (tests/deploy/agent.py) or real services in the host namespaces."""

from __future__ import annotations

import json
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from common.settings import read_host_file
from tests.deploy.netns import Lan

REPO = Path(__file__).resolve().parents[2]
HOSTS = REPO / "deploy" / "hosts"
PORT = 7447


def deployed(host: str) -> dict[str, Any]:
    """A host file of deploy/hosts/ (robot, gpu, router), as a site runs it."""
    return read_host_file(HOSTS / f"{host}.toml")


def deployed_link() -> dict[str, int]:
    """The lease and reconnect period of the robot host's link, as deployed."""
    r = deployed("robot")["router"]
    return {"lease_ms": r["lease_ms"], "reconnect_max_ms": r["reconnect_max_ms"]}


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
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            try:
                ev = json.loads(line)
            except json.JSONDecodeError:
                continue
            ev["_t"] = time.monotonic()  # when the test saw it
            with self._cv:
                self.events.append(ev)
                self._cv.notify_all()

    def _read_err(self) -> None:
        assert self.proc.stderr is not None
        for line in self.proc.stderr:
            self.log.append(line.rstrip())

    def send(self, op: str, **kw: Any) -> None:
        assert self.proc.stdin is not None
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


def _toml_value(v: Any) -> str:
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{json.dumps(k)} = {_toml_value(x)}" for k, x in v.items()) + " }"
    return json.dumps(v)


def host_file(folder: Path, name: str, tables: dict[str, dict[str, Any]]) -> Path:
    """A host TOML: ``{"transport": {...}, "router": {..., "tls": {...}}}``; one level
    of sub-tables (tls, acl) becomes [table.sub]."""
    lines: list[str] = []
    for table, values in tables.items():
        lines.append(f"[{table}]")
        subs = {k: v for k, v in values.items() if isinstance(v, dict)}
        lines += [f"{k} = {_toml_value(v)}" for k, v in values.items() if k not in subs]
        for sub, sv in subs.items():
            lines.append(f"[{table}.{sub}]")
            lines += [f"{json.dumps(k)} = {_toml_value(v)}" for k, v in sv.items()]
    path = folder / f"{name}.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


class SecureLan:
    """The site router in the router namespace (deploy/run-service.sh router, TLS +
    ACL), and per host a router of its own (loopback for the host's processes, TLS
    to the site router, with the host's certificate), as in deploy/hosts/."""

    def __init__(
        self,
        lan: Lan,
        certs: Path,
        folder: Path,
        acl: dict[str, dict],
        lease_ms: int = 3000,
        reconnect_max_ms: int = 200,
    ):
        self.lan, self.certs, self.folder, self.lease_ms = lan, certs, folder, lease_ms
        self.reconnect_max_ms = reconnect_max_ms
        self.acl = acl
        self.routers: dict[str, subprocess.Popen] = {}
        self.configs: dict[str, Path] = {}
        self.agents: list[Agent] = []

    def tls(self, name: str) -> dict[str, str]:
        return {
            "ca": str(self.certs / "ca.crt"),
            "cert": str(self.certs / f"{name}.crt"),
            "key": str(self.certs / f"{name}.key"),
        }

    def _router(self, where: str, config: Path, probe_from: str, ip: str, port: int, timeout: float) -> None:
        proc = self.lan.popen(
            where,
            [str(REPO / "deploy" / "run-service.sh"), "router", "--host-config", str(config)],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        assert proc.stderr is not None
        self.routers[where] = proc
        probe = (
            "import socket,sys,time\nd=time.time()+float(sys.argv[3])\n"
            "while time.time()<d:\n try:\n  socket.create_connection((sys.argv[1],int(sys.argv[2])),0.2)"
            ".close();sys.exit(0)\n except OSError: time.sleep(0.05)\nsys.exit(1)"
        )
        r = self.lan.run(probe_from, [sys.executable, "-c", probe, ip, str(port), str(timeout)], timeout=timeout + 5)
        if r.returncode != 0:
            err = proc.stderr.read() if proc.poll() is not None else ""
            raise RuntimeError(f"router in {where} did not come up: {err[-500:]}")

    def start_router(self, timeout: float = 20.0) -> None:
        listen = [f"tls/{h.gateway}:{PORT}" for h in self.lan.hosts.values()]
        cfg = host_file(
            self.folder,
            "site-router",
            {
                "router": {
                    "mode": "router",
                    "listen": listen,
                    "lease_ms": self.lease_ms,
                    "tls": self.tls("router"),
                    "acl": self.acl,
                }
            },
        )
        host = next(iter(self.lan.hosts.values()))
        self._router("router", cfg, host.name, host.gateway, PORT, timeout)

    def start_host(
        self,
        name: str,
        cert: str,
        robot: str = "pepper1",
        timeout: float = 20.0,
        services: dict[str, dict[str, Any]] | None = None,
    ) -> Path:
        """This host's router (TLS to the site with ``cert``) and its host file, with
        ``services`` tables ({"gsd": {...}}) for the services started by ``service``."""
        h = self.lan.hosts[name]
        cfg = host_file(
            self.folder,
            f"{name}-{cert}",
            {
                "transport": {"mode": "client", "connect": [f"tcp/127.0.0.1:{PORT}"], "robot": robot},
                "router": {
                    "mode": "router",
                    "listen": [f"tcp/127.0.0.1:{PORT}"],
                    "connect": [f"tls/{h.gateway}:{PORT}"],
                    "lease_ms": self.lease_ms,
                    "reconnect_max_ms": self.reconnect_max_ms,
                    "tls": self.tls(cert),
                },
                **(services or {}),
            },
        )
        self._router(name, cfg, name, "127.0.0.1", PORT, timeout)
        self.configs[name] = cfg
        return cfg

    def service(self, host: str, name: str, logs: Path, *extra: str) -> subprocess.Popen:
        """A real service on ``host``, started by deploy/run-service.sh with the host's file;
        its output goes to a log file in ``logs``."""
        log = open(logs / f"{host}-{name}-{time.monotonic_ns()}.log", "wb")
        return self.lan.popen(
            host,
            [str(REPO / "deploy" / "run-service.sh"), name, "--host-config", str(self.configs[host]), *extra],
            stdout=log,
            stderr=subprocess.STDOUT,
            cwd=REPO,
        )

    def agent(
        self, name: str, config: Path | None = None, ready_timeout: float = 20.0, flags: list[str] | None = None
    ) -> Agent:
        """An agent in ``name``'s namespace, with its host file (start_host) unless given."""
        config = config or self.configs[name]
        argv = [sys.executable, "-m", "tests.deploy.agent", "--settings", str(config), "--name", name, *(flags or [])]
        proc = self.lan.popen(
            name,
            argv,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            cwd=REPO,
            bufsize=1,
        )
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
