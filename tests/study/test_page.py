"""The rating page in headless chromium: answers land in the CSV as they are given, a
closed browser loses nothing, and malformed answers are refused with one line."""

import csv
import json
import shutil
import tempfile
import urllib.error
import urllib.request

import pytest

from apps.study.answers import AnswerError, Study
from apps.study.make import MakeOptions, make
from apps.study.sentences import Sentence
from apps.study.serve import StudyServer
from common.paths import shared_data
from tests.browser import CHROMIUM, CHROMIUM_ARGS
from tests.study import fakes

ARGS = [*CHROMIUM_ARGS, "--autoplay-policy=no-user-gesture-required"]


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    video = shared_data("video", "raise_arm_thumbs_up.mp4")
    sentences = [Sentence("a", "breathe in", video), Sentence("b", "look at me", video)]
    make(sentences, out, fakes.voice, fakes.Gestures(), MakeOptions(2, 1, 3, 25, 160, 90, 1), [])
    return out


@pytest.fixture
def folder(built, tmp_path):
    dst = tmp_path / "study"
    shutil.copytree(built, dst)
    return dst


def _post(url, body: bytes):
    req = urllib.request.Request(url + "api/answer", data=body, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=10) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())


def _rows(folder):
    with (folder / "answers.csv").open() as fh:
        return list(csv.DictReader(fh))


def test_answers_are_checked_and_appended(folder):
    study = Study(folder)
    s = study.session()
    assert s["participant"] == "P001" and s["answered"] == []
    clip = s["blocks"][0]["trials"][0]
    good = {"participant": "P001", "block": 0, "trial": 0, "clip": clip, "rating": 7}
    assert study.answer(good)["ok"]
    for bad, needle in [
        ({**good, "trial": 1}, "not that trial's"),
        ({**good, "rating": 11}, "rating 11"),
        ({**good, "rating": "7"}, "rating '7'"),
        ({**good, "participant": "P002"}, "not the one rating now"),
        ({**good, "block": 5}, "no block 5"),
        (good, "already answered"),
        ({"rating": 3}, "without participant"),
        ([1, 2], "JSON object"),
    ]:
        with pytest.raises(AnswerError) as e:
            study.answer(bad)
        assert needle in str(e.value) and "\n" not in str(e.value)
    assert [r["rating"] for r in _rows(folder)] == ["7"]
    again = Study(folder)  # a restarted server knows what was answered
    assert again.session()["answered"] == [[0, 0]]
    with pytest.raises(AnswerError):
        Study(folder, participant="P099")


@pytest.mark.slow
@pytest.mark.browser
def test_rating_page_in_headless_chromium(folder):
    from playwright.sync_api import sync_playwright

    study = Study(folder)
    total = sum(len(b["trials"]) for b in study.playlists["P001"]["blocks"])
    with StudyServer(study, port=0) as server, sync_playwright() as pw:
        url = server.url

        def rate(page, values):
            for v in values:
                page.wait_for_selector("#trial:not(.hidden)")
                page.wait_for_selector(".rate:not([disabled])", timeout=30000)  # enabled once the clip ended
                page.click(f".rate[data-value='{v}']")
                before = page.inner_text("#progress")
                page.click("#next")
                page.wait_for_function(  # the next clip (or the end) is on screen
                    "([p]) => document.getElementById('progress').textContent !== p"
                    " || !document.getElementById('done').classList.contains('hidden')",
                    arg=[before],
                    timeout=10000,
                )

        with tempfile.TemporaryDirectory() as profile:
            ctx = pw.chromium.launch_persistent_context(profile, executable_path=CHROMIUM, args=ARGS, headless=True)
            page = ctx.new_page()
            page.goto(url)
            page.wait_for_selector("#start:not(.hidden)")
            assert "P001" in page.inner_text("#status")
            page.click("#start")
            rate(page, [3, 8, 5])
            page.wait_for_function("document.getElementById('progress').textContent.includes('clip 4')")
            ctx.close()  # the participant closes the browser mid-way
        rows = _rows(folder)
        assert [r["rating"] for r in rows] == ["3", "8", "5"] and [r["trial"] for r in rows] == ["0", "1", "2"]
        trials = study.playlists["P001"]["blocks"][0]["trials"]
        assert [r["clip"] for r in rows] == trials[:3]
        # malformed answers are refused with one line; the page goes on
        assert _post(url, b"{not json")[0] == 400
        code, body = _post(
            url, json.dumps({"participant": "P001", "block": 0, "trial": 3, "clip": "x", "rating": 2}).encode()
        )
        assert code == 400 and "not that trial's" in body["error"]
        with tempfile.TemporaryDirectory() as profile:
            ctx = pw.chromium.launch_persistent_context(profile, executable_path=CHROMIUM, args=ARGS, headless=True)
            page = ctx.new_page()
            page.goto(url)
            page.wait_for_selector("#start:not(.hidden)")
            assert page.inner_text("#start") == "Continue"
            page.click("#start")
            assert "clip 4" in page.inner_text("#progress")  # it carries on where it stopped
            rate(page, [(i % 11) for i in range(total - 3)])
            page.wait_for_selector("#done:not(.hidden)")
            ctx.close()
    rows = _rows(folder)
    assert len(rows) == total and len({(r["block"], r["trial"]) for r in rows}) == total
    assert Study(folder).session()["participant"] == "P002"  # the next participant's turn
