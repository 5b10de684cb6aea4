// sous view: draws the run's tree from run/tree.json, takes the run's events from the
// /events stream (the whole run, then what a live run appends), and shows the tree, the
// blackboard, the plots and the camera frame at the chosen time t. A node's status at t is
// what the trace's last status event at or before t set; seeks start from the nearest
// snapshot, taken every KEYFRAME events, so their cost does not grow with the run.
"use strict";

(() => {
  const STATUSES = ["idle", "running", "success", "failure", "skipped"];
  const CODE = Object.fromEntries(STATUSES.map((s, i) => [s, i]));
  const KEYFRAME = 1024;

  const $ = (id) => document.getElementById(id);
  const el = (tag, cls, text) => {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    return e;
  };

  // ---- the run's data, growing as the stream delivers it ----
  const run = {
    nodes: [],
    status: { t: [], i: [], to: [], reason: [] },
    statusKeys: [], // {cur, last} after KEYFRAME·k events (k = 0: all idle)
    cur: null, // the statuses after every event received (for the next snapshot)
    last: null, // the last non-idle status of each node
    writes: { t: [], key: [], value: [] },
    writeKeys: [new Map()], // the written entries after KEYFRAME·k writes
    board: new Map(),
    initial: new Map(),
    tel: { t: [], fx: [], fy: [], fz: [], x: [], y: [], z: [], node: [] },
    telColumns: null,
    frames: [], // {t, name}, by time
    endTime: 0,
    finished: false,
    report: null,
  };

  const view = {
    t: 0,
    playing: false,
    selected: null,
    collapsed: new Set(),
    rows: [],
    shownStatus: null, // per node: the class string on screen
    dirtyPlots: true,
    timings: { treeDrawMs: null, lastSeekMs: null },
    boardRows: new Map(), // entry → its table row
    boardOrder: null,
    detailsOf: null, // the node the details panel was built for, and with how many events
    detailsEvents: 0,
    statusCell: null,
    historyLines: [],
  };

  // ---- reading the stream ----

  function addTrace(lines) {
    for (const line of lines) {
      if (!line) continue;
      let e;
      try {
        e = JSON.parse(line);
      } catch {
        continue;
      }
      if (e.event === "status") addStatus(e);
      else if (e.event === "write") addWrite(e);
      if (e.t > run.endTime) run.endTime = e.t;
    }
  }

  function addStatus(e) {
    const s = run.status;
    if (s.t.length > 0 && s.t.length % KEYFRAME === 0) {
      run.statusKeys.push({ cur: run.cur.slice(), last: run.last.slice() });
    }
    const to = CODE[e.to] ?? 0;
    s.t.push(e.t);
    s.i.push(e.i);
    s.to.push(to);
    s.reason.push(e.reason ?? null);
    run.cur[e.i] = to;
    if (to !== 0) run.last[e.i] = to;
  }

  function scopedKey(e) {
    return e.scope ? `${e.scope}/${e.key}` : e.key;
  }

  function addWrite(e) {
    const w = run.writes;
    if (w.t.length > 0 && w.t.length % KEYFRAME === 0) run.writeKeys.push(new Map(run.board));
    const key = scopedKey(e);
    const value = JSON.stringify(e.value);
    w.t.push(e.t);
    w.key.push(key);
    w.value.push(value);
    run.board.set(key, value);
  }

  function addTelemetry(lines) {
    for (const line of lines) {
      if (!line) continue;
      const cells = line.split(",");
      if (cells[0] === "t_s") {
        const at = (name) => cells.indexOf(name);
        run.telColumns = {
          t: 0, fx: at("fx_n"), fy: at("fy_n"), fz: at("fz_n"),
          x: at("tcp_x_m"), y: at("tcp_y_m"), z: at("tcp_z_m"), node: at("node"),
        };
        continue;
      }
      const c = run.telColumns;
      if (!c) continue;
      const tel = run.tel;
      const t = +cells[c.t];
      tel.t.push(t);
      for (const k of ["fx", "fy", "fz", "x", "y", "z"]) tel[k].push(+cells[c[k]]);
      tel.node.push(cells[c.node]);
      if (t > run.endTime) run.endTime = t;
    }
    view.dirtyPlots = true;
  }

  function frameTime(name) {
    let m = /^(\d{6,})_/.exec(name);
    if (m) return +m[1] / 1000;
    m = /_t(\d+(?:\.\d+)?)s\.png$/.exec(name);
    return m ? +m[1] : null;
  }

  function addFrames(names) {
    for (const name of names) {
      if (!name || name.endsWith("_raw.png")) continue; // the annotated twin is shown
      const t = frameTime(name);
      if (t === null) continue;
      run.frames.push({ t, name });
    }
    run.frames.sort((a, b) => a.t - b.t || (a.name < b.name ? -1 : 1));
  }

  // ---- time: what holds at t ----

  /** Number of entries of the sorted `times` that are ≤ t. */
  function countUpTo(times, t) {
    let lo = 0;
    let hi = times.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }

  function statusesAt(t) {
    const s = run.status;
    const n = countUpTo(s.t, t);
    const k = Math.min(Math.floor(n / KEYFRAME), run.statusKeys.length - 1);
    const key = run.statusKeys[k];
    const cur = key.cur.slice();
    const last = key.last.slice();
    for (let j = k * KEYFRAME; j < n; j++) {
      const to = s.to[j];
      cur[s.i[j]] = to;
      if (to !== 0) last[s.i[j]] = to;
    }
    return { cur, last, count: n };
  }

  function boardAt(t) {
    const w = run.writes;
    const n = countUpTo(w.t, t);
    const k = Math.min(Math.floor(n / KEYFRAME), run.writeKeys.length - 1);
    const board = new Map(run.writeKeys[k]);
    for (let j = k * KEYFRAME; j < n; j++) board.set(w.key[j], w.value[j]);
    return { board, count: n };
  }

  // ---- the tree ----

  function buildTree() {
    const started = performance.now();
    const box = $("tree");
    box.textContent = "";
    const frag = document.createDocumentFragment();
    view.rows = run.nodes.map((n) => {
      const row = el("div", "node");
      row.dataset.i = n.i;
      row.dataset.status = "idle";
      row.dataset.id = n.id;
      row.setAttribute("role", "treeitem");
      row.style.paddingLeft = `${n.depth * 16 + 4}px`;
      if (n.kind === "subtree") row.classList.add("subtree");
      row.append(el("span", "tog", n.size > 1 ? "▾" : ""));
      row.append(el("span", "badge"));
      row.append(el("span", "kind", n.kind));
      if (n.name) row.append(el("span", "name", n.name));
      const params = Object.entries(n.params || {}).map(([k, v]) => `${k}=${v}`);
      if (params.length) {
        const p = el("span", "params", params.join("  "));
        p.title = params.join("\n");
        row.append(p);
      }
      row.title = `${n.id}\n${n.file}:${n.line}:${n.column}`;
      frag.append(row);
      return row;
    });
    box.append(frag);
    view.shownStatus = new Int16Array(run.nodes.length).fill(-1);
    void box.offsetHeight; // the layout is part of the drawing
    view.timings.treeDrawMs = performance.now() - started;
    const subtrees = run.nodes.filter((n) => n.kind === "subtree").length;
    $("tree-summary").textContent = `${run.nodes.length} nodes, ${subtrees} subtree uses`;
  }

  function applyCollapse() {
    const hidden = new Uint8Array(run.nodes.length);
    for (const i of view.collapsed) {
      const n = run.nodes[i];
      for (let j = i + 1; j < i + n.size; j++) hidden[j] = 1;
    }
    run.nodes.forEach((n, i) => {
      view.rows[i].classList.toggle("hidden", hidden[i] === 1);
      if (n.size > 1) view.rows[i].firstChild.textContent = view.collapsed.has(i) ? "▸" : "▾";
    });
  }

  function paintStatuses(st) {
    // One attribute per row that changed: the colours are attribute selectors in the CSS.
    for (let i = 0; i < view.rows.length; i++) {
      const cur = st.cur[i];
      const was = cur === 0 ? st.last[i] : 0;
      const code = cur * 8 + was;
      if (view.shownStatus[i] === code) continue;
      view.shownStatus[i] = code;
      const row = view.rows[i];
      row.dataset.status = STATUSES[cur];
      if (was) row.dataset.was = STATUSES[was];
      else delete row.dataset.was;
    }
  }

  // ---- the side panels ----

  function paintBoard(b) {
    const body = $("blackboard");
    // One row for every entry the run has had so far, made once and kept in order; a seek
    // hides the entries not yet written at t and changes only the values that differ.
    const keys = [...new Set([...run.initial.keys(), ...run.board.keys()])].sort();
    const order = keys.join("\n");
    if (view.boardOrder !== order) {
      view.boardOrder = order;
      body.textContent = "";
      for (const key of keys) {
        let row = view.boardRows.get(key);
        if (!row) {
          const tr = el("div", "entry");
          tr.dataset.key = key;
          const value = el("span", "value");
          const next = el("button", "", "next ▶");
          next.title = `Jump to the next write of ${key}`;
          next.dataset.key = key;
          tr.append(el("span", "key", key), value, next);
          row = { tr, value, shown: null, fresh: false };
          view.boardRows.set(key, row);
        }
        body.append(row.tr);
      }
    }
    const fresh = new Set();
    // The writes of the last 0.25 s are highlighted.
    const w = run.writes;
    for (let j = b.count - 1; j >= 0 && w.t[j] > view.t - 0.25; j--) fresh.add(w.key[j]);
    let present = 0;
    for (const key of keys) {
      const row = view.boardRows.get(key);
      const value = b.board.has(key) ? b.board.get(key) : run.initial.get(key);
      const absent = value === undefined;
      if (row.tr.hidden !== absent) row.tr.hidden = absent;
      if (absent) continue;
      present++;
      if (row.shown !== value) {
        row.shown = value;
        row.tr.dataset.value = value;
        row.value.textContent = value.length > 120 ? `${value.slice(0, 117)}…` : value;
        row.value.title = value;
      }
      const isFresh = fresh.has(key);
      if (row.fresh !== isFresh) {
        row.fresh = isFresh;
        row.tr.classList.toggle("fresh", isFresh);
      }
    }
    $("bb-count").textContent = `${present} entries`;
  }

  function paintDetails(st) {
    const box = $("node-info");
    const i = view.selected;
    if (i === null) return;
    if (view.detailsOf === i && view.detailsEvents === run.status.t.length) {
      view.statusCell.textContent = STATUSES[st.cur[i]];
      for (const line of view.historyLines) line.classList.toggle("future", line.t > view.t);
      return;
    }
    view.detailsOf = i;
    view.detailsEvents = run.status.t.length;
    view.historyLines = [];
    const n = run.nodes[i];
    box.className = "";
    box.textContent = "";
    const table = el("table");
    const row = (k, v) => {
      const tr = el("tr");
      const cell = el("td", "", v);
      tr.append(el("td", "muted", k), cell);
      table.append(tr);
      return cell;
    };
    row("kind", n.kind);
    row("id", n.id);
    view.statusCell = row("status", STATUSES[st.cur[i]]);
    row("at", `${n.file}:${n.line}:${n.column}`);
    for (const [k, v] of Object.entries(n.params || {})) row(`port ${k}`, v);
    box.append(table);
    if (n.source) box.append(el("pre", "", n.source));
    const nav = el("div");
    const prev = el("button", "", "◀ previous change");
    prev.addEventListener("click", () => jumpToNodeChange(i, -1));
    const next = el("button", "", "next change ▶");
    next.addEventListener("click", () => jumpToNodeChange(i, +1));
    nav.append(prev, " ", next);
    box.append(nav);
    const s = run.status;
    const history = el("div", "history");
    let shown = 0;
    for (let j = 0; j < s.t.length && shown < 2000; j++) {
      if (s.i[j] !== i) continue;
      shown++;
      const reason = s.reason[j] ? ` — ${s.reason[j]}` : "";
      const line = el("div", s.t[j] > view.t ? "future" : "", `${s.t[j].toFixed(3)} s  ${STATUSES[s.to[j]]}${reason}`);
      const t = s.t[j];
      line.t = t;
      line.addEventListener("click", () => seek(t));
      view.historyLines.push(line);
      history.append(line);
    }
    if (!shown) history.append(el("div", "muted", "never ticked"));
    box.append(el("h2", "", "History"), history);
  }

  function paintFrame() {
    const f = run.frames;
    if (!f.length) return;
    let lo = 0;
    let hi = f.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (f[mid].t <= view.t) lo = mid + 1;
      else hi = mid;
    }
    const frame = f[Math.max(lo - 1, 0)];
    const src = `run/frames/${encodeURIComponent(frame.name)}`;
    const img = $("frame");
    img.hidden = false;
    if (img.dataset.name !== frame.name) {
      img.dataset.name = frame.name;
      img.src = src;
    }
    $("frame-caption").textContent = `${frame.name} (t = ${frame.t.toFixed(3)} s)`;
  }

  // ---- the plots ----

  const plots = {
    force: { id: "force-plot", title: "force on the tool (N)", series: ["fx", "fy", "fz"], colors: ["#d33a2c", "#2e9e44", "#1f5fbf"], base: null },
    position: { id: "position-plot", title: "tool position (m)", series: ["x", "y", "z"], colors: ["#d33a2c", "#2e9e44", "#1f5fbf"], base: null },
  };

  function drawPlotBase(p) {
    const canvas = $(p.id);
    const w = canvas.clientWidth || 600;
    const h = canvas.clientHeight || 170;
    canvas.width = w;
    canvas.height = h;
    const base = document.createElement("canvas");
    base.width = w;
    base.height = h;
    const g = base.getContext("2d");
    g.fillStyle = "#fff";
    g.fillRect(0, 0, w, h);
    const tel = run.tel;
    const pad = { l: 44, r: 8, t: 16, b: 16 };
    p.frame = { w, h, pad };
    g.fillStyle = "#333";
    g.font = "11px system-ui, sans-serif";
    g.fillText(p.title, pad.l, 11);
    if (!tel.t.length) {
      p.base = base;
      return;
    }
    let lo = Infinity;
    let hi = -Infinity;
    for (const s of p.series) {
      for (const v of tel[s]) {
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
    }
    if (!(hi > lo)) {
      hi = lo + 1;
      lo -= 1;
    }
    const span = Math.max(run.endTime, 1e-9);
    const x = (t) => pad.l + ((w - pad.l - pad.r) * t) / span;
    const y = (v) => pad.t + ((h - pad.t - pad.b) * (hi - v)) / (hi - lo);
    g.strokeStyle = "#e4e7ea";
    g.beginPath();
    for (const v of [lo, (lo + hi) / 2, hi]) {
      g.moveTo(pad.l, y(v));
      g.lineTo(w - pad.r, y(v));
      g.fillText(v.toPrecision(3), 2, y(v) + 4);
    }
    g.stroke();
    g.fillText(`${span.toFixed(1)} s`, w - pad.r - 40, h - 3);
    // One vertical segment per pixel column (min to max): a long run draws in one pass.
    p.series.forEach((s, k) => {
      g.strokeStyle = p.colors[k];
      g.beginPath();
      const values = tel[s];
      let col = -1;
      let mn = 0;
      let mx = 0;
      const flush = () => {
        if (col >= 0) {
          g.lineTo(col, y(mn));
          g.lineTo(col, y(mx));
        }
      };
      for (let j = 0; j < values.length; j++) {
        const c = Math.round(x(tel.t[j]));
        if (c !== col) {
          flush();
          col = c;
          mn = mx = values[j];
          if (j === 0) g.moveTo(c, y(values[j]));
        } else {
          if (values[j] < mn) mn = values[j];
          if (values[j] > mx) mx = values[j];
        }
      }
      flush();
      g.stroke();
      g.fillStyle = p.colors[k];
      g.fillText(s, w - pad.r - 60 + k * 20, 11);
    });
    p.base = base;
    p.x = x;
  }

  function paintPlots() {
    for (const p of Object.values(plots)) {
      if (view.dirtyPlots || !p.base) drawPlotBase(p);
      const canvas = $(p.id);
      const g = canvas.getContext("2d");
      g.drawImage(p.base, 0, 0);
      if (p.x) {
        const cx = p.x(view.t);
        g.strokeStyle = "#000";
        g.beginPath();
        g.moveTo(cx, p.frame.pad.t);
        g.lineTo(cx, p.frame.h - p.frame.pad.b);
        g.stroke();
      }
    }
    view.dirtyPlots = false;
  }

  function plotTime(p, event) {
    const canvas = $(p.id);
    const r = canvas.getBoundingClientRect();
    const { pad, w } = p.frame || { pad: { l: 44, r: 8 }, w: r.width };
    const frac = (event.clientX - r.left - pad.l) / (w - pad.l - pad.r);
    return Math.min(Math.max(frac, 0), 1) * run.endTime;
  }

  // ---- seeking and jumping ----

  /** Shows the run at time t; returns the milliseconds it took. */
  function seek(t) {
    const started = performance.now();
    view.t = Math.min(Math.max(t, 0), run.endTime);
    const st = statusesAt(view.t);
    paintStatuses(st);
    paintBoard(boardAt(view.t));
    paintDetails(st);
    paintFrame();
    paintPlots();
    $("time").max = run.endTime;
    $("time").value = view.t;
    $("clock").textContent = `${view.t.toFixed(3)} s`;
    document.body.dataset.t = view.t;
    view.timings.lastSeekMs = performance.now() - started;
    return view.timings.lastSeekMs;
  }

  function jumpToFailure(direction) {
    const s = run.status;
    if (direction > 0) {
      for (let j = countUpTo(s.t, view.t); j < s.t.length; j++) {
        if (s.to[j] === CODE.failure) return select(s.i[j], s.t[j]);
      }
    } else {
      for (let j = countUpTo(s.t, view.t - 1e-9) - 1; j >= 0; j--) {
        if (s.to[j] === CODE.failure) return select(s.i[j], s.t[j]);
      }
    }
    flash("no failure that way");
  }

  function jumpToWrite(key) {
    const w = run.writes;
    for (let j = countUpTo(w.t, view.t); j < w.t.length; j++) {
      if (w.key[j] === key) return seek(w.t[j]);
    }
    flash(`no later write of ${key}`);
  }

  function jumpToNodeChange(i, direction) {
    const s = run.status;
    if (direction > 0) {
      for (let j = countUpTo(s.t, view.t); j < s.t.length; j++) {
        if (s.i[j] === i) return seek(s.t[j]);
      }
    } else {
      for (let j = countUpTo(s.t, view.t - 1e-9) - 1; j >= 0; j--) {
        if (s.i[j] === i) return seek(s.t[j]);
      }
    }
    flash("no change of this node that way");
  }

  function select(i, t) {
    if (view.selected !== null) view.rows[view.selected].classList.remove("selected");
    view.selected = i;
    // Unfold what hides it.
    for (let p = run.nodes[i].parent; p !== undefined && p !== null; p = run.nodes[p].parent) {
      view.collapsed.delete(p);
    }
    applyCollapse();
    view.rows[i].classList.add("selected");
    view.rows[i].scrollIntoView({ block: "nearest" });
    seek(t === undefined ? view.t : t);
  }

  function flash(text) {
    const state = $("state");
    const before = state.textContent;
    state.textContent = text;
    setTimeout(() => {
      if (state.textContent === text) state.textContent = before;
    }, 1500);
  }

  // ---- playing ----

  let lastFrame = null;
  function tickPlay(now) {
    if (!view.playing) return;
    if (lastFrame !== null) {
      const speed = +$("speed").value;
      const next = view.t + ((now - lastFrame) / 1000) * speed;
      seek(next);
      if (next >= run.endTime && run.finished) setPlaying(false);
    }
    lastFrame = now;
    requestAnimationFrame(tickPlay);
  }

  function setPlaying(on) {
    view.playing = on;
    $("play").textContent = on ? "❚❚" : "▶";
    if (on) {
      $("follow").checked = false;
      if (view.t >= run.endTime) view.t = 0;
      lastFrame = null;
      requestAnimationFrame(tickPlay);
    }
  }

  // ---- wiring ----

  let pending = false;
  function scheduleRender() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      const follow = $("follow").checked && !view.playing;
      seek(follow ? run.endTime : view.t);
      const events = run.status.t.length + run.writes.t.length;
      $("state").textContent = run.finished
        ? `${run.report?.status ?? "finished"} · ${events} events`
        : `live · ${events} events`;
      document.body.dataset.events = events;
    });
  }

  function connect(resolveReady) {
    const source = new EventSource("events");
    const split = (e) => e.data.split("\n");
    source.addEventListener("trace", (e) => {
      addTrace(split(e));
      scheduleRender();
      if (!run.finished) resolveReady();
    });
    source.addEventListener("telemetry", (e) => {
      addTelemetry(split(e));
      scheduleRender();
    });
    source.addEventListener("frames", (e) => {
      addFrames(split(e));
      scheduleRender();
    });
    source.addEventListener("end", (e) => {
      source.close();
      run.finished = true;
      try {
        run.report = JSON.parse(e.data);
      } catch {
        run.report = null;
      }
      document.body.dataset.finished = "1";
      view.dirtyPlots = true;
      const wanted = new URLSearchParams(location.search).get("t");
      if (wanted !== null) {
        $("follow").checked = false;
        view.t = +wanted;
      }
      scheduleRender();
      requestAnimationFrame(() => resolveReady());
    });
    source.onerror = () => {
      if (!run.finished) $("state").textContent = "connection lost: retrying…";
    };
  }

  function wire() {
    $("play").addEventListener("click", () => setPlaying(!view.playing));
    $("time").addEventListener("input", (e) => {
      $("follow").checked = false;
      seek(+e.target.value);
    });
    $("blackboard").addEventListener("click", (e) => {
      const key = e.target.dataset?.key;
      if (e.target.tagName === "BUTTON" && key !== undefined) jumpToWrite(key);
    });
    $("prev-failure").addEventListener("click", () => jumpToFailure(-1));
    $("next-failure").addEventListener("click", () => jumpToFailure(+1));
    $("follow").addEventListener("change", () => scheduleRender());
    $("expand-all").addEventListener("click", () => {
      view.collapsed.clear();
      applyCollapse();
    });
    $("collapse-subtrees").addEventListener("click", () => {
      run.nodes.forEach((n) => n.kind === "subtree" && view.collapsed.add(n.i));
      applyCollapse();
    });
    $("tree").addEventListener("click", (e) => {
      const row = e.target.closest(".node");
      if (!row) return;
      const i = +row.dataset.i;
      if (e.target.classList.contains("tog") && run.nodes[i].size > 1) {
        if (view.collapsed.has(i)) view.collapsed.delete(i);
        else view.collapsed.add(i);
        applyCollapse();
        return;
      }
      select(i);
    });
    for (const p of Object.values(plots)) {
      $(p.id).addEventListener("click", (e) => {
        $("follow").checked = false;
        seek(plotTime(p, e));
      });
    }
    document.addEventListener("keydown", (e) => {
      if (e.target.tagName === "INPUT" && e.target.type !== "range") return;
      if (e.key === " ") {
        e.preventDefault();
        setPlaying(!view.playing);
      } else if (e.key === "ArrowRight" && e.target.type !== "range") {
        seek(view.t + 0.1);
      } else if (e.key === "ArrowLeft" && e.target.type !== "range") {
        seek(view.t - 0.1);
      }
    });
    window.addEventListener("resize", () => {
      view.dirtyPlots = true;
      scheduleRender();
    });
  }

  async function start() {
    let resolveReady;
    const ready = new Promise((r) => {
      resolveReady = r;
    });
    // What tests and benchmarks drive (a browser under CDP): the same functions the page uses.
    window.sousView = {
      ready,
      // A seek from outside stops following the live run, as moving the slider does.
      seek: (t) => {
        $("follow").checked = false;
        return seek(t);
      },
      // Whether a redraw is still queued (a test reads the page only when none is).
      settled: () => !pending,
      statuses: () => Array.from(statusesAt(view.t).cur, (c) => STATUSES[c]),
      blackboard: () => {
        const entries = new Map(run.initial);
        for (const [k, v] of boardAt(view.t).board) entries.set(k, v);
        return Object.fromEntries(entries);
      },
      events: () => run.status.t.length + run.writes.t.length,
      endTime: () => run.endTime,
      finished: () => run.finished,
      timings: view.timings,
      select,
    };
    wire();
    const response = await fetch("run/tree.json");
    if (!response.ok) {
      $("state").textContent = `cannot read tree.json (${response.status})`;
      return;
    }
    const map = await response.json();
    if (map.format !== 1) {
      $("state").textContent = `tree.json format ${map.format} is not the one this page reads (1)`;
      return;
    }
    run.nodes = map.nodes;
    run.cur = new Uint8Array(run.nodes.length);
    run.last = new Uint8Array(run.nodes.length);
    run.statusKeys.push({ cur: run.cur.slice(), last: run.last.slice() });
    for (const [k, v] of Object.entries(map.blackboard || {})) run.initial.set(k, JSON.stringify(v));
    document.title = `sous view · ${map.name}`;
    $("title").textContent = map.name;
    buildTree();
    connect(resolveReady);
  }

  start();
})();
