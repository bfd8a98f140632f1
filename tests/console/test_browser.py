"""The console in a real headless chromium: the real arbiter (record backend), the
console's bus adapter and web server, and the page clicked as an operator would."""

from __future__ import annotations

import time

import numpy as np
import pytest
from playwright.sync_api import expect

from apps.console.app import ConsoleServer
from apps.console.auth import Auth
from apps.console.model import ConsoleState
from apps.console.replay import Replay, load
from apps.console.settings import ConsoleSettings
from common import keys
from common.codec import decode
from common.messages import CameraFrame, Label, MotionState, Utterance
from common.recording import read
from tests.conftest import Collector
from tests.console.conftest import artifact
from tests.console.test_replay import RECORDINGS

pytestmark = pytest.mark.browser
LOCAL = ConsoleSettings(listen="127.0.0.1:0")
TIMEOUT_MS = 30_000  # generous: the machine may be loaded; the waits end as soon as the page shows it


def sentences(n: int = 3):
    """The first ``n`` recorded utterances and their labels, as they travelled."""
    utts = list(read(RECORDINGS / "utterances.mcap"))[:n]
    ids = {decode(u.payload, Utterance).utterance_id for u in utts}
    labels = [m for m in read(RECORDINGS / "labels_trajectories.mcap") if m.key.endswith("/gsd/label")]
    return utts, [m for m in labels if decode(m.payload, Label).utterance_id in ids]


def test_live_page_shows_the_chain_and_its_estop_stops_the_arbiter(chain, browser):
    states = Collector()
    chain.arbiter_bus.subscribe(keys.MOTION_STATE, MotionState, states)
    server = ConsoleServer(LOCAL, chain.state, Auth(""), sender=chain.live).start()
    try:
        page = browser.new_page()
        page.goto(server.url)
        robot = page.locator('[data-robot="pepper1"]')
        mode = robot.locator("h2 .mode")
        mode.filter(has_text="inactive").wait_for(timeout=TIMEOUT_MS)
        robot.locator('.services li[data-service="motion"].up').wait_for(timeout=TIMEOUT_MS)

        utts, labels = sentences()
        for m in [*utts, *labels]:
            chain.arbiter_bus.publish_raw(m.key, m.payload)
        rows = robot.locator(".utt-table tbody tr")
        rows.nth(len(utts) - 1).wait_for(timeout=TIMEOUT_MS)
        for m in labels:
            lab = decode(m.payload)
            row = robot.locator(f'.utt-table tr[data-id="{lab.utterance_id}"]')
            row.locator("td.label", has_text=lab.label.value).wait_for(timeout=TIMEOUT_MS)
            row.locator("td.outcome", has_text="dropped").wait_for(timeout=TIMEOUT_MS)  # inactive arbiter

        labels_seen = [decode(m.payload).label.value for m in labels]
        robot.locator(".f-label").select_option("CONSENT")
        expect(rows).to_have_count(labels_seen.count("CONSENT"), timeout=TIMEOUT_MS)
        robot.locator(".f-label").select_option("")
        robot.locator(".f-outcome").select_option("executed")
        expect(rows).to_have_count(0, timeout=TIMEOUT_MS)  # all dropped: the arbiter was inactive
        robot.locator(".f-outcome").select_option("")
        expect(rows).to_have_count(len(utts), timeout=TIMEOUT_MS)

        frame = np.zeros((120, 160, 3), np.uint8)
        frame[:, 80:] = (40, 160, 220)
        chain.arbiter_bus.publish(keys.CAMERA, CameraFrame(robot="pepper1", seq=7, t=time.time(), image=frame))
        robot.locator(".camera-img").wait_for(state="visible", timeout=TIMEOUT_MS)
        robot.locator(".camera-note", has_text="mimic is not running").wait_for(timeout=TIMEOUT_MS)

        robot.locator('button[data-command="activate"]').click()
        mode.filter(has_text="active").wait_for(timeout=TIMEOUT_MS)
        estop = robot.locator("button.estop")
        assert estop.inner_text() == "E-STOP"
        estop.click()
        robot.locator("button.estop", has_text="STOPPED").wait_for(timeout=TIMEOUT_MS)
        assert mode.inner_text() == "e-stopped"
        assert states.wait_for(1, 5) and any(s.estop for s in states.wait_for(1, 5))  # the arbiter itself says so

        robot.locator('button[data-command="activate"]').click()  # refused while e-stopped
        page.locator("#errors .error", has_text="release first").wait_for(timeout=TIMEOUT_MS)
        page.evaluate("ws.send('{not json')")
        page.locator("#errors .error", has_text="not JSON").wait_for(timeout=TIMEOUT_MS)
        page.locator("#sec-malformed", has_text="1").wait_for(timeout=TIMEOUT_MS)

        page.screenshot(path=str(artifact("console-live.png")), full_page=True)
        robot.locator('button[data-command="release"]').click()
        mode.filter(has_text="inactive").wait_for(timeout=TIMEOUT_MS)
        assert estop.inner_text() == "E-STOP"
        assert not chain.state.robots["pepper1"].flags.estop
    finally:
        server.stop()


def test_replay_page_scrubs_the_recording(browser):
    entries, skipped = load(RECORDINGS / "utterances.mcap")
    state = ConsoleState(["pepper1"])
    replay = Replay(state, entries, "utterances.mcap", skipped)
    replay.seek(replay.duration)
    server = ConsoleServer(LOCAL, state, Auth(""), timeline=replay).start()
    try:
        page = browser.new_page()
        page.goto(server.url)
        rows = page.locator('[data-robot="pepper1"] .utt-table tbody tr')
        rows.nth(len(entries) - 1).wait_for(timeout=TIMEOUT_MS)
        assert page.locator("#timeline").is_visible()
        page.locator("#tl-range").fill(str(round(entries[1].t + 0.01, 2)))
        expect(rows).to_have_count(2, timeout=TIMEOUT_MS)
        expect(page.locator('[data-robot="pepper1"] button.estop')).to_be_disabled()
        page.evaluate("ws.send(JSON.stringify({type: 'command', robot: 'pepper1', command: 'estop'}))")
        page.locator("#errors .error", has_text="replay sends no commands").wait_for(timeout=TIMEOUT_MS)
        page.screenshot(path=str(artifact("console-replay.png")), full_page=True)
    finally:
        server.stop()
        replay.close()


def test_a_token_page_refuses_a_wrong_token_and_opens_with_the_right_one(browser):
    token = "browser-test-token-0123"
    state = ConsoleState(["pepper1"])
    server = ConsoleServer(LOCAL, state, Auth(token), sender=None).start()
    try:
        page = browser.new_page()
        page.goto(server.url)
        page.fill("#token", "wrong-token")
        page.click("button[type=submit]")
        page.locator("#login-error", has_text="wrong token").wait_for(timeout=TIMEOUT_MS)
        assert state.security["rejected_logins"] == 1
        page.fill("#token", token)
        page.click("button[type=submit]")
        page.locator("#link", has_text="connected").wait_for(timeout=TIMEOUT_MS)
        page.locator("#sec-logins", has_text="1").wait_for(timeout=TIMEOUT_MS)
    finally:
        server.stop()
