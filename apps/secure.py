"""``medgest secure acl|zenoh-config|roles``: what a host file makes of the bus security
(common/secure.py), printed for a site that runs its own ``zenohd -c``."""

from __future__ import annotations

import argparse
import json

from common.cliargs import UsageError, host_transport


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("secure", help="print the access control or zenoh config a host file makes, or the roles")
    acts = p.add_subparsers(dest="act", metavar="ACT")
    acts.required = True
    a = acts.add_parser("acl", help="the access-control JSON of a router host file")
    z = acts.add_parser("zenoh-config", help="the full zenoh config of a host file (for zenohd -c)")
    for q in (a, z):
        q.add_argument("file", help="TOML host file (deploy/hosts/)")
        q.add_argument(
            "--table",
            default="auto",
            help="table of the host file to read (default: [router] if there is one, else [transport])",
        )
    a.set_defaults(func=cmd_acl)
    z.set_defaults(func=cmd_zenoh_config)
    acts.add_parser("roles", help="list the roles and their streams").set_defaults(func=cmd_roles)


def _transport(args: argparse.Namespace):
    from common.settings import SettingsError, read_host_file

    try:
        data = read_host_file(args.file)
    except SettingsError as exc:
        raise UsageError(str(exc)) from None
    table = args.table
    if table == "auto":
        table = "router" if "router" in data else "transport"
    if not isinstance(data.get(table), dict):
        raise UsageError(f"{args.file} has no [{table}] table")
    return host_transport(argparse.Namespace(settings=args.file), table)


def cmd_acl(args: argparse.Namespace) -> int:
    from common.secure import acl_json

    t = _transport(args)
    if not t.acl:
        raise UsageError(f"{args.file} has no acl table ([router.acl])")
    print(json.dumps(acl_json(t.acl), indent=2))
    return 0


def cmd_zenoh_config(args: argparse.Namespace) -> int:
    from common.bus import zenoh_config

    print(str(zenoh_config(_transport(args), hub=True)))
    return 0


def cmd_roles(args: argparse.Namespace) -> int:
    from common.secure import ROLES

    for name, r in ROLES.items():
        print(
            f"{name}: {r.doc}\n  publish:   {', '.join(r.publish) or '-'}\n  subscribe: {', '.join(r.subscribe) or '-'}"
            f"\n  announce:  {', '.join(r.services) or '-'}"
        )
    return 0
