"""Per-skeleton bone-name tables, auto-detection and user tables.

A table maps the roles the retargeter needs to joint names of one rig:
``hips`` (bottom of the spine), ``chest`` (the upper spine the clavicles hang
from), ``neck``, ``head``, and per side ``*_arm`` (shoulder joint = start of the
upper arm), ``*_forearm`` (elbow) and ``*_hand`` (wrist). Names are matched
after stripping a namespace prefix such as ``mixamorig:``. A user table is a JSON
object with the same keys (``--skeleton FILE.json``).
"""

from __future__ import annotations

import json
from pathlib import Path

from services.sgen.bvh import BVHError, Motion

ROLES = ("hips", "chest", "neck", "head", "l_arm", "l_forearm", "l_hand", "r_arm", "r_forearm", "r_hand")


def _lr(left: str, right: str, arm: str, fore: str, hand: str) -> dict[str, str]:
    return {
        "l_arm": arm.format(left),
        "l_forearm": fore.format(left),
        "l_hand": hand.format(left),
        "r_arm": arm.format(right),
        "r_forearm": fore.format(right),
        "r_hand": hand.format(right),
    }


#: most specific first: auto-detection takes the first table whose names all exist
TABLES: dict[str, dict[str, str]] = {
    # Trinity / GENEA 2020 (57 joints with fingers): Spine..Spine3, Neck, Neck1, Head
    "trinity": {
        "hips": "Hips",
        "chest": "Spine3",
        "neck": "Neck",
        "head": "Head",
        **_lr("Left", "Right", "{}Arm", "{}ForeArm", "{}Hand"),
    },
    # Semantic Gesticulator (72 joints): Spine, Spine1, Spine2, Neck, Neck1, Head; *Shoulder = clavicle
    "sg72": {
        "hips": "Hips",
        "chest": "Spine2",
        "neck": "Neck",
        "head": "Head",
        **_lr("Left", "Right", "{}Arm", "{}ForeArm", "{}Hand"),
    },
    # CMU mocap (31 joints): Hips, LowerBack, Spine, Spine1, Neck, Neck1, Head
    "cmu": {
        "hips": "Hips",
        "chest": "Spine1",
        "neck": "Neck",
        "head": "Head",
        **_lr("Left", "Right", "{}Arm", "{}ForeArm", "{}Hand"),
    },
    # Bandai-Namco research motion dataset (22 joints)
    "bandai": {
        "hips": "Hips",
        "chest": "Chest",
        "neck": "Neck",
        "head": "Head",
        **_lr("L", "R", "UpperArm_{}", "LowerArm_{}", "Hand_{}"),
    },
    # Mixamo-style and other rigs with a single Spine above the hips
    "generic": {
        "hips": "Hips",
        "chest": "Spine",
        "neck": "Neck",
        "head": "Head",
        **_lr("Left", "Right", "{}Arm", "{}ForeArm", "{}Hand"),
    },
}
#: names that must also exist for a table to be chosen automatically (tell rigs apart)
MARKERS: dict[str, tuple[str, ...]] = {
    "trinity": ("Spine3", "Neck1"),
    "sg72": ("Spine2", "Neck1"),
    "cmu": ("LowerBack",),
    "bandai": (),
    "generic": (),
}


def _strip(name: str) -> str:
    return name.rsplit(":", 1)[-1]


def _resolve(motion: Motion, table: dict[str, str], table_name: str) -> dict[str, int]:
    by_name = {_strip(j.name): i for i, j in enumerate(motion.joints)}
    missing = [table[r] for r in ROLES if table.get(r) not in by_name]
    if missing:
        raise BVHError(f"skeleton {table_name!r}: joints {', '.join(missing)} not in the file")
    return {r: by_name[table[r]] for r in ROLES}


def load_table(path: str | Path) -> dict[str, str]:
    """A user table from JSON (every role -> joint name)."""
    p = Path(path)
    try:
        obj = json.loads(p.read_text())
    except FileNotFoundError:
        raise BVHError(f"skeleton table {p}: no such file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise BVHError(f"skeleton table {p}: cannot read JSON: {exc}") from None
    if not isinstance(obj, dict) or not all(isinstance(obj.get(r), str) for r in ROLES):
        raise BVHError(f"skeleton table {p} must map every role {', '.join(ROLES)} to a joint name")
    return {r: obj[r] for r in ROLES}


def detect(motion: Motion) -> str:
    """Name of the first table whose joints and markers all exist in ``motion``."""
    names = {_strip(j.name) for j in motion.joints}
    for name, table in TABLES.items():
        if all(table[r] in names for r in ROLES) and all(m in names for m in MARKERS[name]):
            return name
    raise BVHError(
        f"unknown skeleton (none of {', '.join(TABLES)} fits; "
        "pass --skeleton NAME or a JSON table mapping "
        f"{', '.join(ROLES)} to joint names)"
    )


def resolve_skeleton(motion: Motion, skeleton: str = "auto") -> tuple[str, dict[str, int]]:
    """(table name, role -> joint index) for ``skeleton``: auto, a table name, or a JSON file."""
    if skeleton == "auto":
        name = detect(motion)
        return name, _resolve(motion, TABLES[name], name)
    if skeleton in TABLES:
        return skeleton, _resolve(motion, TABLES[skeleton], skeleton)
    if skeleton.endswith(".json"):
        return Path(skeleton).name, _resolve(motion, load_table(skeleton), skeleton)
    raise BVHError(f"unknown skeleton {skeleton!r}; accepted: auto, {', '.join(TABLES)} or a .json table")
