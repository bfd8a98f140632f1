"""The flags every command shares (common.cliargs): ``--json OUT`` writes the result to a
file (its folder made) or to standard output for ``-``; a path it cannot write is one line."""

from __future__ import annotations

import argparse
import json

import pytest

from common.cliargs import UsageError, add_json_arg, write_json


def test_json_out_writes_a_file_with_its_folder_or_stdout_and_a_bad_path_is_one_line(tmp_path, capsys):
    write_json(str(tmp_path / "new" / "r.json"), {"a": 1})
    assert json.loads((tmp_path / "new" / "r.json").read_text()) == {"a": 1}
    write_json("-", {"b": [1, 2]})
    assert json.loads(capsys.readouterr().out) == {"b": [1, 2]}
    (tmp_path / "f").write_text("")
    with pytest.raises(UsageError, match="cannot write"):
        write_json(str(tmp_path / "f" / "r.json"), {})


def test_an_optional_json_flag_given_bare_means_stdout_and_a_required_one_needs_its_path():
    p = argparse.ArgumentParser()
    add_json_arg(p, "the report")
    assert p.parse_args([]).json_out is None
    assert p.parse_args(["--json"]).json_out == "-"
    assert p.parse_args(["--json", "r.json"]).json_out == "r.json"
    q = argparse.ArgumentParser(exit_on_error=False)
    add_json_arg(q, "the metrics", required=True)
    assert q.parse_args(["--json", "-"]).json_out == "-"
    with pytest.raises(SystemExit):
        q.parse_args([])
