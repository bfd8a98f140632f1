"""Parts chosen by name (common.registry): the named attribute, imported on demand; an
unknown name is one line that lists the accepted ones."""

from __future__ import annotations

import json

import pytest

from common.registry import load


def test_a_name_loads_its_attribute_and_an_unknown_one_lists_the_accepted():
    registry = {"dumps": "json:dumps", "loads": "json:loads"}
    assert load(registry, "loads", "codec") is json.loads
    with pytest.raises(ValueError, match=r"unknown codec 'yaml'; accepted: dumps, loads"):
        load(registry, "yaml", "codec")
