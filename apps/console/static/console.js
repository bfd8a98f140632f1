// medgest console page: renders the server's updates, sends operator commands.
// Every text from the bus goes in with textContent, never as HTML.
"use strict";

const JOINTS = ["HeadYaw", "HeadPitch", "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
  "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "HipRoll", "HipPitch"];
const SVGNS = "http://www.w3.org/2000/svg";
const robots = {};          // robot id -> {data, el, rows: Map, filters}
let offset = 0;             // server clock - this browser's clock, seconds
let timeline = null;
let ws = null;
let nextId = 1;
// timing marks for the tests and benchmarks/console_bench.py: when each utterance row
// and each arbiter mode first showed on this page (ms since the epoch, this browser's clock)
window.medgest = { rows: {}, modes: [], updates: 0 };

function el(parent, tag, text, cls) {
  const e = document.createElement(tag);
  if (text !== undefined && text !== null) e.textContent = String(text);
  if (cls) e.className = cls;
  if (parent) parent.appendChild(e);
  return e;
}

function now() {
  if (timeline) return timeline.start_wall + timeline.t;
  return Date.now() / 1000 + offset;
}

function ago(t) {
  if (t === null || t === undefined) return "-";
  const s = Math.max(0, now() - t);
  return s < 60 ? `${s.toFixed(1)} s ago` : `${Math.round(s / 60)} min ago`;
}

function showError(message) {
  const box = document.getElementById("errors");
  const p = el(null, "p", message, "error");
  box.prepend(p);
  while (box.children.length > 5) box.lastChild.remove();
}

function send(msg) {
  if (!ws || ws.readyState !== WebSocket.OPEN) {
    showError("not connected to the console: nothing was sent");
    return;
  }
  ws.send(JSON.stringify(msg));
}

function robotView(id) {
  if (robots[id]) return robots[id];
  const tpl = document.getElementById("robot-template").content.cloneNode(true);
  const section = tpl.querySelector("section");
  section.dataset.robot = id;
  section.querySelector(".robot-id").textContent = id;
  document.getElementById("robots").appendChild(tpl);
  const view = { data: { utterance_ids: [] }, el: section, rows: new Map() };
  section.querySelectorAll("button[data-command]").forEach((b) => {
    if (document.body.dataset.mode === "replay") {
      b.disabled = true;
      b.title = "a replay sends no commands to any robot";
    }
    b.addEventListener("click", () => {
      const command = b.dataset.command;
      if (document.body.dataset.mode === "replay") {
        showError("a replay sends no commands to any robot");
        return;
      }
      view.pending = command;
      renderArbiter(id);
      send({ type: "command", robot: id, command, reason: "console", id: `c${nextId++}` });
    });
  });
  section.querySelectorAll(".filters select").forEach((s) => s.addEventListener("change", () => renderRows(id)));
  const jt = section.querySelector(".joints tbody");
  JOINTS.forEach((j) => {
    const tr = el(jt, "tr");
    el(tr, "th", j);
    el(tr, "td", "-").dataset.joint = j;
  });
  robots[id] = view;
  return view;
}

function merge(id, part) {
  const v = robotView(id);
  for (const [k, val] of Object.entries(part)) {
    if (k === "utterances") {
      const byId = v.data.rows || (v.data.rows = {});
      val.forEach((r) => { byId[r.id] = r; });
    } else {
      v.data[k] = val;
    }
  }
  if (v.data.rows && part.utterance_ids) {
    const keep = new Set(part.utterance_ids);
    for (const k of Object.keys(v.data.rows)) if (!keep.has(k)) delete v.data.rows[k];
  }
  if (part.commands && v.pending) {
    const open = part.commands.some((c) => c.status === "pending" && c.command === v.pending);
    if (!open) v.pending = null;
  }
  if (part.commands) {
    v.seenCommands = v.seenCommands || new Set();
    part.commands.forEach((c) => {
      if (c.status === "refused" && !v.seenCommands.has(c.id)) showError(`${id}: ${c.command} refused: ${c.detail}`);
      if (c.status !== "pending") v.seenCommands.add(c.id);
    });
  }
}

// parts: the sections an update changed (none: the once-a-second refresh of the ages)
function render(id, parts) {
  const all = !parts;
  renderArbiter(id);
  if (all || parts.services) renderServices(id);
  if (parts && parts.figure) renderFigure(id);
  if (all || parts.camera || parts.services) renderCamera(id);
  if (parts && parts.utterances) renderRows(id);
}

function renderArbiter(id) {
  const v = robots[id];
  const d = v.data;
  const s = v.el;
  const a = d.arbiter || {};
  const mode = s.querySelector(".mode");
  mode.textContent = a.mode || "no state yet";
  mode.dataset.mode = a.mode || "none";
  if (a.mode && v.lastMode !== a.mode) {
    v.lastMode = a.mode;
    window.medgest.modes.push({ robot: id, mode: a.mode, at: Date.now() });
  }
  const estop = s.querySelector(".estop");
  estop.textContent = a.estop ? "STOPPED" : v.pending === "estop" ? "stopping…" : "E-STOP";
  estop.classList.toggle("stopped", !!a.estop);
  s.querySelector(".a-mode").textContent = a.mode || "-";
  s.querySelector(".a-backend").textContent = a.backend || "-";
  s.querySelector(".a-watchdog").textContent = a.fault ? `fault: ${a.fault}` : a.mode ? `ok (${a.backend_faults || 0} faults so far)` : "-";
  s.querySelector(".a-watchdog").classList.toggle("bad", !!a.fault);
  s.querySelector(".a-pose").textContent = a.at_safe_pose ? "at the safe pose" : a.at_rest ? "at rest" : a.mode ? "moving or held" : "-";
  s.querySelector(".a-exec").textContent = a.executing ? `${a.executing}${a.queued && a.queued.length ? ` (+${a.queued.length} queued)` : ""}` : "nothing";
  const lc = a.last_command;
  s.querySelector(".a-last").textContent = lc ? `${lc.command} (${lc.reason || "no reason"}) ${ago(lc.at)}` : "none seen";
  s.querySelector(".a-state-at").textContent = ago(a.state_at);
  s.querySelector(".a-counters").textContent = a.mode
    ? `executed ${a.executed} · dropped ${a.dropped} · stale ${a.stale} · upstream lost ${a.upstream_lost} · rejected ${a.rejected}` : "-";
  const cmds = s.querySelector(".commands");
  cmds.replaceChildren();
  (d.commands || []).slice(-5).reverse().forEach((c) => {
    const when = c.confirm_ms !== null ? ` after ${c.confirm_ms} ms` : "";
    const li = el(cmds, "li", `${c.command}: ${c.status}${when}${c.detail ? ` — ${c.detail}` : ""}`, c.status);
    li.dataset.command = c.command;
  });
}

function renderServices(id) {
  const v = robots[id];
  const ul = v.el.querySelector(".services");
  ul.replaceChildren();
  const lost = [];
  for (const [name, svc] of Object.entries(v.data.services || {})) {
    const li = el(ul, "li", `${name}${svc.instances > 1 ? ` x${svc.instances}` : ""}`, svc.alive ? "up" : "down");
    li.dataset.service = name;
    if (svc.rejected) el(li, "small", ` rejected ${svc.rejected}${svc.last_reject ? `: ${svc.last_reject}` : ""}`);
    if (!svc.alive && svc.lost_at) lost.push(`${name} lost ${ago(svc.lost_at)}`);
  }
  const warn = v.el.querySelector(".lost-warning");
  warn.hidden = lost.length === 0;
  warn.textContent = lost.length ? `Warning: ${lost.join(", ")}` : "";
}

function renderFigure(id) {
  const f = robots[id].data.figure;
  if (!f) return;
  for (const view of ["front", "side"]) {
    const svg = robots[id].el.querySelector(`.fig-${view}`);
    svg.replaceChildren();
    const ground = document.createElementNS(SVGNS, "line");
    ground.setAttribute("x1", "-0.6"); ground.setAttribute("x2", "0.6");
    ground.setAttribute("y1", "0.82"); ground.setAttribute("y2", "0.82");
    ground.setAttribute("class", "ground");
    svg.appendChild(ground);
    for (const [name, pts] of Object.entries(f[view])) {
      const pl = document.createElementNS(SVGNS, "polyline");
      pl.setAttribute("points", pts.map(([x, z]) => `${x},${-z}`).join(" "));
      pl.setAttribute("class", `limb ${name}`);
      svg.appendChild(pl);
    }
    const head = f[view].head[1];
    const c = document.createElementNS(SVGNS, "circle");
    c.setAttribute("cx", head[0]); c.setAttribute("cy", -head[1]); c.setAttribute("r", f.head_radius);
    c.setAttribute("class", "head");
    svg.appendChild(c);
  }
  robots[id].el.querySelectorAll(".joints td").forEach((td, i) => {
    td.textContent = `${f.pose[i].toFixed(3)} rad`;
  });
}

// a binary message: 4-byte big-endian header length, the JSON header, the JPEG
function onFrame(buf) {
  const n = new DataView(buf).getUint32(0);
  const meta = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 4, n)));
  const v = robotView(meta.robot);
  const url = URL.createObjectURL(new Blob([new Uint8Array(buf, 4 + n)], { type: "image/jpeg" }));
  const img = v.el.querySelector(".camera-img");
  img.src = url;
  if (v.frameUrl) URL.revokeObjectURL(v.frameUrl);
  v.frameUrl = url;
  const first = !v.data.camera;
  v.data.camera = meta;
  if (first) renderCamera(meta.robot); // the note's age is refreshed once a second with the rest
  if (meta.last) {
    requestAnimationFrame(() => {
      if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify({ type: "ack", what: "frame", rev: meta.rev }));
    });
  }
}

function renderCamera(id) {
  const v = robots[id];
  const cam = v.data.camera;
  const mimic = (v.data.services || {}).mimic;
  const img = v.el.querySelector(".camera-img");
  const note = v.el.querySelector(".camera-note");
  img.hidden = !cam;
  note.textContent = !cam ? "no camera frame" : mimic && mimic.alive ? `frame ${cam.seq}, ${ago(cam.at)}` : `mimic is not running; last frame ${ago(cam.at)}`;
}

function renderRows(id) {
  const v = robots[id];
  const tbody = v.el.querySelector(".utt-table tbody");
  const fl = v.el.querySelector(".f-label").value;
  const fo = v.el.querySelector(".f-outcome").value;
  const rows = v.data.rows || {};
  const ids = (v.data.utterance_ids || Object.keys(rows)).slice().reverse();
  const frag = document.createDocumentFragment();
  let shown = 0;
  for (const uid of ids) {
    const r = rows[uid];
    if (!r) continue;
    if (!window.medgest.rows[uid]) window.medgest.rows[uid] = Date.now();
    if (fl && r.label !== fl) continue;
    const ended = r.status === "executed" || r.status === "dropped";
    if (fo && (fo === "open" ? ended : r.status !== fo)) continue;
    const tr = el(frag, "tr", null, r.status);
    tr.dataset.id = r.id;
    el(tr, "td", r.seq ?? "");
    el(tr, "td", r.text, "text");
    el(tr, "td", r.label || "…", "label");
    el(tr, "td", r.confidence !== null ? r.confidence.toFixed(2) : "");
    el(tr, "td", r.backend);
    el(tr, "td", r.path || "", "path");
    el(tr, "td", r.status, "outcome");
    el(tr, "td", r.reason, "reason");
    el(tr, "td", r.latency_ms !== null ? `${Math.round(r.latency_ms)} ms` : "");
    shown += 1;
  }
  tbody.replaceChildren(frag);
  v.el.querySelector(".u-count").textContent = `${shown} of ${ids.length} shown`;
}

function renderSecurity(sec, notices) {
  document.getElementById("sec-logins").textContent = sec.rejected_logins;
  document.getElementById("sec-malformed").textContent = sec.malformed_messages;
  document.getElementById("sec-refused").textContent = sec.refused_commands;
  const list = document.getElementById("notices");
  list.replaceChildren();
  (notices || []).slice().reverse().forEach((n) => el(list, "li", n.message));
  document.getElementById("security-log").hidden = !(notices || []).length;
}

function renderTimeline(tl) {
  timeline = tl;
  document.getElementById("timeline").hidden = false;
  const range = document.getElementById("tl-range");
  range.max = tl.duration;
  if (document.activeElement !== range) range.value = tl.t;
  document.getElementById("tl-time").textContent = `${tl.t.toFixed(1)} / ${tl.duration.toFixed(1)} s`;
  document.getElementById("tl-source").textContent = `${tl.source} · ${tl.shown} of ${tl.messages} messages${tl.skipped ? `, ${tl.skipped} undecodable` : ""}`;
}

function onUpdate(u) {
  window.medgest.updates += 1;
  offset = u.sent_at - Date.now() / 1000;
  if (u.timeline) renderTimeline(u.timeline);
  for (const [id, part] of Object.entries(u.robots || {})) {
    merge(id, part);
    render(id, part);
  }
  if (u.security) renderSecurity(u.security, u.notices);
}

function connect() {
  const link = document.getElementById("link");
  ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws`);
  ws.binaryType = "arraybuffer";
  ws.onopen = () => { link.textContent = "connected"; link.className = "badge up"; };
  ws.onmessage = (ev) => {
    if (ev.data instanceof ArrayBuffer) { onFrame(ev.data); return; }
    let m;
    try { m = JSON.parse(ev.data); } catch (e) { showError("the console sent something that is not JSON"); return; }
    if (m.type === "update") {
      onUpdate(m);
      // drawn: ask for the next (the server holds later changes until then, and sends them as one)
      requestAnimationFrame(() => {
        if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify({ type: "ack", rev: m.rev }));
      });
    }
    else if (m.type === "error") showError(m.message);
  };
  ws.onclose = (ev) => {
    link.textContent = ev.code === 4401 ? "not logged in" : ev.code === 4403 ? "refused (origin)" : "disconnected: retrying";
    link.className = "badge down";
    if (ev.code === 4401) { location.reload(); return; }
    setTimeout(connect, 1000);
  };
}

function wireTimeline() {
  const range = document.getElementById("tl-range");
  range.addEventListener("input", () => send({ type: "seek", t: Number(range.value) }));
  document.getElementById("tl-play").addEventListener("click", () => send({ type: "play", speed: Number(document.getElementById("tl-speed").value) }));
  document.getElementById("tl-pause").addEventListener("click", () => send({ type: "play", speed: 0 }));
}

document.addEventListener("DOMContentLoaded", () => {
  wireTimeline();
  connect();
  setInterval(() => { for (const id of Object.keys(robots)) { render(id); } }, 1000);
});
