import json
import math

import numpy as np
import pytest
from pydantic import BaseModel, ConfigDict, Field

from common import keys, trajfile
from common.joints import JOINT_NAMES
from common.settings import SettingsError, load_settings


def test_keys_are_built_in_one_place():
    assert keys.key("pepper1", keys.UTTERANCE) == "medgest/pepper1/asr/utterance"
    assert keys.key("*", keys.UTTERANCE) == "medgest/*/asr/utterance"
    assert keys.parse_alive("medgest/pepper2/alive/gsd/ab12") == ("pepper2", "gsd", "ab12")
    assert keys.parse_alive("medgest/pepper2/gsd/label") is None
    with pytest.raises(ValueError, match="unknown stream"):
        keys.key("pepper1", "asr/utterances")
    with pytest.raises(ValueError, match="robot id"):
        keys.key("pep/per", keys.LABEL)


class Demo(BaseModel):
    model_config = ConfigDict(extra="forbid")
    model: str = Field("tiny.en")
    threshold: float = Field(0.5, ge=0, le=1)
    backend: str = "embedded"


def test_settings_layers_file_env_flags(tmp_path):
    f = tmp_path / "host.toml"
    f.write_text('[gsd]\nthreshold = 0.2\nmodel = "base"\n')
    env = {"MEDGEST_GSD__THRESHOLD": "0.3", "MEDGEST_ASR__MODEL": "x"}
    s = load_settings(Demo, "gsd", f, ["backend=cascade"], env=env)
    assert (s.model, s.threshold, s.backend) == ("base", 0.3, "cascade")


def test_settings_errors_are_one_line_and_say_what_is_accepted(tmp_path):
    with pytest.raises(SettingsError, match="accepted: model, threshold, backend"):
        load_settings(Demo, "gsd", None, ["colour=red"], env={})
    with pytest.raises(SettingsError, match="threshold"):
        load_settings(Demo, "gsd", None, ["threshold=7"], env={})
    bad = tmp_path / "bad.toml"
    bad.write_text("[gsd\n")
    with pytest.raises(SettingsError, match="not valid TOML"):
        load_settings(Demo, "gsd", bad, [], env={})
    with pytest.raises(SettingsError, match="does not exist"):
        load_settings(Demo, "gsd", tmp_path / "none.toml", [], env={})


def test_trajectory_file_round_trip_and_reorder(tmp_path):
    p = tmp_path / "t.json"
    angles = np.tile(np.arange(12) / 10, (3, 1))
    trajfile.save(p, np.array([0, 0.5, 1.0]), angles)
    back = trajfile.load(p)
    np.testing.assert_allclose(back.angles, angles)
    assert back.duration == 1.0
    obj = json.loads(p.read_text())
    obj["joint_names"] = list(reversed(JOINT_NAMES))
    obj["angles"] = [list(reversed(r)) for r in obj["angles"]]
    np.testing.assert_allclose(trajfile.parse(obj).angles, angles)


@pytest.mark.parametrize(
    "obj,msg",
    [
        ([], "top level"),
        ({"joint_names": JOINT_NAMES[:3], "times": [0], "angles": [[0] * 12]}, "joint_names"),
        ({"joint_names": list(JOINT_NAMES), "times": [0, 1], "angles": [[0] * 12]}, "2 times but 1"),
        ({"joint_names": list(JOINT_NAMES), "times": [0], "angles": [[0] * 11]}, "12 numbers"),
        ({"joint_names": list(JOINT_NAMES), "times": [1, 1], "angles": [[0] * 12] * 2}, "strictly increase"),
        ({"joint_names": list(JOINT_NAMES), "times": [0], "angles": [[math.nan] * 12]}, "NaN"),
        ({"joint_names": list(JOINT_NAMES), "times": ["a"], "angles": [[0] * 12]}, "non-numeric"),
        ({"joint_names": ["X"] * 12, "times": [0], "angles": [[0] * 12]}, "unknown joint names"),
    ],
)
def test_bad_trajectory_files_are_explained(obj, msg):
    with pytest.raises(trajfile.TrajectoryFileError, match=msg):
        trajfile.parse(obj)


def test_lenient_parse_keeps_nan_for_repair():
    obj = {"joint_names": list(JOINT_NAMES), "times": [0, 0], "angles": [[math.nan] * 12, [0] * 12]}
    assert np.isnan(trajfile.parse(obj, strict=False).angles[0, 0])
