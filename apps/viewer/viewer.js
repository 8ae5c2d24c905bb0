// The teamplay match viewer: plays a replay embedded in this page (no network, no build step).
// window.teamplayViewer is its interface, for people at the console and for tests.
"use strict";

(function () {
  const viewer = (window.teamplayViewer = { errors: [] });
  window.addEventListener("error", (e) => viewer.errors.push(String(e.message)));
  viewer.ready = load().then(start).catch((e) => {
    viewer.errors.push(String(e && e.stack ? e.stack : e));
    fill(document.getElementById("panel"), node("h2", {}, "Cannot read the replay"),
      node("p", {}, String(e)));
    throw e;
  });

  // ------------------------------------------------------------------ the page's nodes
  // Every string from the replay reaches the page as text (a text node), never as markup.

  function node(tag, props, ...children) {
    // an element with its properties (class, dataset, style as objects) and children:
    // strings become text nodes, null and false are left out
    const el = document.createElement(tag);
    for (const [key, value] of Object.entries(props || {})) {
      if (key === "dataset" || key === "style") Object.assign(el[key], value);
      else if (key === "class") el.className = value;
      else el.setAttribute(key, value);
    }
    for (const child of children.flat(Infinity)) {
      if (child === null || child === undefined || child === false) continue;
      el.append(child instanceof Node ? child : document.createTextNode(String(child)));
    }
    return el;
  }

  function fill(el, ...children) {
    // `el` holding `children` only
    el.replaceChildren(...children.flat(Infinity).filter((c) => c !== null && c !== undefined));
    return el;
  }

  // ------------------------------------------------------------------ the replay

  async function load() {
    const text64 = document.getElementById("replay-data").textContent.trim();
    const binary = atob(text64);
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("gzip"));
    const text = await new Response(stream).text();
    const lines = text.split("\n").filter((line) => line.length);
    const header = JSON.parse(lines[0]);
    const frames = [];
    let result = null;
    for (let i = 1; i < lines.length; i++) {
      const record = JSON.parse(lines[i]);
      if (record.result) result = record.result;
      else frames.push(record);
    }
    const marks = JSON.parse(document.getElementById("marks-data").textContent);
    return { header, frames, result, marks };
  }

  function decisionsOf(frames, count) {
    // each frame's record of every robot: the trace's changes carried forward
    const out = new Array(frames.length);
    let current = new Array(count).fill(null);
    frames.forEach((frame, index) => {
      if (frame.trace) {
        current = current.slice();
        for (const [key, change] of Object.entries(frame.trace)) {
          const i = Number(key);
          current[i] = change.stopped ? null : Object.assign({}, current[i] || {}, change);
        }
      }
      out[index] = current;
    });
    return out;
  }

  function eventsOf(frames) {
    const out = [];
    frames.forEach((frame, index) => {
      for (const event of frame.events || []) {
        if (["goal", "pass", "free_ball", "fault", "shot_clock"].includes(event.kind)) {
          out.push(Object.assign({}, event, { frame: index }));  // (the frame is the index)
        }
      }
    });
    return out;
  }

  // ------------------------------------------------------------------ the page

  function start(data) {
    const { header, frames, marks } = data;
    const rules = header.rules;
    const robots = header.robots;
    const teams = header.teams || [null, null];
    const names = { west: header.home, east: header.away };
    const colours = { west: "#285ad8", east: "#dc3c28" };
    const decisions = decisionsOf(frames, robots.length);
    const events = eventsOf(frames);
    const field = document.getElementById("field");
    const ctx = field.getContext("2d");
    const timeline = document.getElementById("timeline");
    const tctx = timeline.getContext("2d");
    const scrubber = document.getElementById("scrubber");
    const state = { frame: 0, playing: false, speed: 1, selected: -1, trails: false, heat: false };
    const L = rules.field_length, W = rules.field_width, depth = rules.goal_depth;
    const margin = 0.08;
    const scale = field.width / (L + 2 * depth + 2 * margin);
    field.height = Math.round((W + 2 * margin) * scale);
    const px = (x, y) => [(x + L / 2 + depth + margin) * scale, (W / 2 + margin - y) * scale];
    scrubber.max = String(frames.length - 1);
    const heat = heatMap(frames, rules);
    const goalAt = new Map(events.filter((e) => e.kind === "goal").map((e) => [e.frame, e]));

    fill(document.getElementById("legend"), ["west", "east"].map((side) =>
      node("span", { class: "team" }, node("span", { class: "swatch", style: { background: colours[side] } }),
        `${names[side]} (${side === "west" ? "west, kicks off" : "east"})`)));

    function teamOf(i) { return teams[robots[i].side === "west" ? 0 : 1]; }

    function roleOf(i, frame) {
      const record = decisions[frame][i];
      const team = teamOf(i);
      if (!record || record.role === undefined || !team) return "";
      return team.roles[record.role] || "";
    }

    function doubledAt(frame) {
      const out = new Set();
      for (const mark of marks) {
        if (mark.start <= frame && frame <= mark.end) {
          robots.forEach((r, i) => {
            if (r.side === mark.side && mark.players.includes(r.player)) out.add(i);
          });
        }
      }
      return out;
    }

    function ballAt(frame) {
      const goal = goalAt.get(frame);
      return goal && goal.ball ? goal.ball : frames[frame].ball;
    }

    // -------------------------------------------------------------- drawing

    function drawField() {
      ctx.fillStyle = "#227834";
      ctx.fillRect(0, 0, field.width, field.height);
      ctx.strokeStyle = "#ececec";
      ctx.lineWidth = 2;
      const [x0, y0] = px(-L / 2, W / 2), [x1, y1] = px(L / 2, -W / 2);
      ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
      ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(...px(0, W / 2)); ctx.lineTo(...px(0, -W / 2)); ctx.stroke();
      ctx.beginPath(); ctx.arc(...px(0, 0), 0.25 * scale, 0, 2 * Math.PI); ctx.stroke();
      for (const sign of [-1, 1]) {
        const [gx0, gy0] = px(sign * L / 2, rules.goal_width / 2);
        const [gx1, gy1] = px(sign * (L / 2 + depth), -rules.goal_width / 2);
        ctx.fillStyle = "#c8c8c8";
        ctx.fillRect(Math.min(gx0, gx1), gy0, Math.abs(gx1 - gx0), gy1 - gy0);
        ctx.lineWidth = 2;
        ctx.strokeRect(Math.min(gx0, gx1), gy0, Math.abs(gx1 - gx0), gy1 - gy0);
      }
    }

    function drawHeat() {
      const { grid, columns, rows, top } = heat;
      const cw = L / columns, ch = W / rows;
      for (let c = 0; c < columns; c++) {
        for (let r = 0; r < rows; r++) {
          const v = grid[c * rows + r] / top;
          if (v <= 0) continue;
          const [x, y] = px(-L / 2 + c * cw, W / 2 - r * ch);
          ctx.fillStyle = `rgba(255, 200, 0, ${Math.min(0.75, v * 0.9)})`;
          ctx.fillRect(x, y, cw * scale + 0.5, ch * scale + 0.5);
        }
      }
    }

    function trail(from, to, at) {
      // the path from frame `from` to `to`, lifted where it jumps (a free ball, a goal's reset)
      let last = null;
      for (let k = from; k <= to; k++) {
        const [x, y] = at(k);
        const jump = last === null || Math.hypot(x - last[0], y - last[1]) > 0.25;
        const [cx, cy] = px(x, y);
        if (jump) ctx.moveTo(cx, cy); else ctx.lineTo(cx, cy);
        last = [x, y];
      }
    }

    function drawTrails(frame) {
      const from = Math.max(0, frame - 60);
      robots.forEach((r, i) => {
        ctx.strokeStyle = r.side === "west" ? "rgba(40,90,216,0.45)" : "rgba(220,60,40,0.45)";
        ctx.lineWidth = 2;
        ctx.beginPath();
        trail(from, frame, (k) => frames[k].robots[i]);
        ctx.stroke();
      });
      ctx.strokeStyle = "rgba(255,150,0,0.6)";
      ctx.beginPath();
      trail(from, frame, (k) => frames[k].ball);
      ctx.stroke();
    }

    function drawRobots(frame) {
      const r = rules.robot_radius * scale;
      const doubled = doubledAt(frame);
      frames[frame].robots.forEach(([x, y, heading], i) => {
        const [cx, cy] = px(x, y);
        ctx.fillStyle = colours[robots[i].side];
        ctx.beginPath(); ctx.arc(cx, cy, r, 0, 2 * Math.PI); ctx.fill();
        ctx.strokeStyle = "#000"; ctx.lineWidth = 1; ctx.stroke();
        ctx.strokeStyle = "#fff"; ctx.lineWidth = 2;
        ctx.beginPath(); ctx.moveTo(cx, cy);
        ctx.lineTo(cx + r * Math.cos(heading), cy - r * Math.sin(heading)); ctx.stroke();
        if (i === state.selected) {
          ctx.strokeStyle = "#ffe14d"; ctx.lineWidth = 3;
          ctx.beginPath(); ctx.arc(cx, cy, r + 4, 0, 2 * Math.PI); ctx.stroke();
        }
        if (doubled.has(i)) {
          ctx.strokeStyle = "#ffb000"; ctx.setLineDash([4, 3]); ctx.lineWidth = 2;
          ctx.beginPath(); ctx.arc(cx, cy, r + 8, 0, 2 * Math.PI); ctx.stroke();
          ctx.setLineDash([]);
        }
        ctx.fillStyle = "#fff"; ctx.font = "bold 13px system-ui, sans-serif";
        ctx.textAlign = "center"; ctx.textBaseline = "middle";
        ctx.fillText(String(robots[i].player), cx, cy);
        const role = roleOf(i, frame);
        if (role) {
          ctx.font = "11px system-ui, sans-serif"; ctx.fillStyle = "#fff7c2";
          ctx.fillText(role, cx, cy + r + 9);
        }
      });
    }

    function drawBall(frame) {
      const [bx, by] = px(...ballAt(frame));
      ctx.fillStyle = "#ff9600";
      ctx.beginPath(); ctx.arc(bx, by, Math.max(3, rules.ball_radius * scale), 0, 2 * Math.PI);
      ctx.fill(); ctx.strokeStyle = "#000"; ctx.lineWidth = 1; ctx.stroke();
      const goal = goalAt.get(frame);
      if (goal) {
        const team = names[goal.side], known = goal.by !== undefined && goal.by !== null;
        const label = goal.own_goal
          ? `OWN GOAL${known ? ` (${names[goal.by_side || goal.side]} #${goal.by})` : ""} for ${team}`
          : `GOAL ${team}${known ? ` (#${goal.by})` : ""}`;
        ctx.font = "bold 24px system-ui, sans-serif"; ctx.textAlign = "center";
        ctx.fillStyle = "rgba(0,0,0,0.55)";
        ctx.fillRect(field.width / 2 - 230, 14, 460, 38);
        ctx.fillStyle = "#ffe14d"; ctx.fillText(label, field.width / 2, 34);
      }
    }

    function drawTimeline(frame) {
      const w = timeline.width, h = timeline.height, last = Math.max(1, frames.length - 1);
      tctx.clearRect(0, 0, w, h);
      for (const mark of marks) {
        const x0 = (mark.start / last) * w, x1 = ((mark.end + 1) / last) * w;
        tctx.fillStyle = "#ffb000";
        tctx.fillRect(x0, mark.side === "west" ? 2 : 10, Math.max(2, x1 - x0), 7);
      }
      for (const event of events) {
        const x = (event.frame / last) * w;
        if (event.kind === "goal") {
          tctx.fillStyle = colours[event.side]; tctx.fillRect(x - 1.5, 0, 3, h);
        } else if (event.kind === "free_ball" || event.kind === "shot_clock") {
          tctx.fillStyle = "#9aa0b4"; tctx.fillRect(x, h - 8, 1, 8);
        } else if (event.kind === "fault") {
          tctx.fillStyle = "#b00020"; tctx.fillRect(x - 1, h - 14, 2, 14);
        }
      }
      tctx.fillStyle = "#1d2230"; tctx.fillRect((frame / last) * w - 1, 0, 2, h);
    }

    function draw() {
      const frame = state.frame;
      drawField();
      if (state.heat) drawHeat();
      if (state.trails) drawTrails(frame);
      drawRobots(frame);
      drawBall(frame);
      drawTimeline(frame);
      const f = frames[frame];
      const [west, east] = f.score || [0, 0];
      document.getElementById("score").textContent = `${names.west} ${west} : ${east} ${names.east}`;
      document.getElementById("clock").textContent = clock(f.t);
      document.getElementById("frameinfo").textContent =
        `frame ${frame} of ${frames.length - 1} · ${f.t.toFixed(2)} s`;
      scrubber.value = String(frame);
      if (state.selected >= 0) panel();
      highlightEvent(frame);
    }

    // -------------------------------------------------------------- the robot panel

    function panel() {
      // built from nodes: every name, line and value from the replay is a text node
      const i = state.selected, frame = state.frame;
      const robot = robots[i], team = teamOf(i), record = decisions[frame][i];
      const el = document.getElementById("panel");
      const head = node("h2", {}, node("span", { class: "swatch", style: { background: colours[robot.side] } }),
        ` ${names[robot.side]} #${robot.player}`);
      if (!team || !record) {
        fill(el, head, node("p", { class: "hint" }, record === null && team
          ? "Stopped, or no decision recorded at this step."
          : "This replay has no decision trace (record it with teamplay match --replay)."));
        return;
      }
      const role = team.roles[record.role];
      const rows = [["role", node("b", { id: "panel-role" }, role)]];
      rows.push(["why", whyNodes(record, team, robot, role)]);
      if (record.branch !== undefined && record.branch >= 0 && team.branches[record.branch]) {
        const [path, file, line] = team.branches[record.branch];
        rows.push(["branch", [path, node("br"), node("code", {}, `${file}:${line}`)]]);
      }
      if (record.sent) {
        const sent = Object.entries(record.sent).map(([k, v]) =>
          `${k} = ${typeof v === "number" ? (v / 1000).toFixed(3) : String(v)}`);
        rows.push(["broadcast", sent.length ? sent.flatMap((line, k) => (k ? [node("br"), line] : [line])) : "—"]);
      }
      if (record.values && record.values.length && team.learn) {
        const cells = team.learn.map((action, k) => node("tr", { class: action === role ? "chosen" : "" },
          node("td", {}, action),
          node("td", {}, record.values[k] === null ? "—" : (record.values[k] / 1000).toFixed(3))));
        rows.push(["learned", node("table", {}, cells)]);
      }
      fill(el, head, node("dl", {}, rows.map(([k, v]) => [node("dt", {}, k), node("dd", {}, v)])));
    }

    function number(thousandths) {
      return thousandths === null || thousandths === undefined ? "—" : (thousandths / 1000).toFixed(3);
    }

    // how each kind of assign step's record reads (dsl/runtime/records.py): [the nodes of its
    // line, whether this robot got its role from it]
    const recordViews = {
      closest: rankedView,
      lowest: rankedView,
      optimal(entry, step, team, robot) {
        const given = entry.given.map(([r, q]) => `${team.roles[r]} to #${q}`).join(", ");
        const mine = entry.costs.map((c, k) => `${(step.by || [])[k]} ${number(c)}`).join(", ");
        const got = entry.given.some(([, q]) => q === robot.player);
        return [[`optimal (${step.at}): ${given}; my costs ${mine}`], got];
      },
      match(entry, step, team, robot) {
        const pairs = entry.pairs.map(([q, t]) => `#${q} on #${t}`).join(", ") || "nobody";
        const mine = entry.pairs.find(([q]) => q === robot.player);
        const own = mine ? `; I mark #${mine[1]} at ` : "";
        const far = mine ? [node("span", { class: "my-key" }, number(entry.distances[mine[1]]))] : [];
        return [[`match ${step.by} for ${step.roles.join("/")} to ${step.to} (`,
          node("code", null, String(step.at)), `): ${pairs}${own}`, ...far], Boolean(mine)];
      },
    };

    function rankedView(entry, step, team, robot) {
      const won = entry.winners.includes(robot.player);
      const by = entry.sensed ? "(sensed: no teammate heard) distance" : String(step.by);
      const parts = [`${step.kind} ${by} for ${step.roles.join("/")} (`, node("code", null, String(step.at)), "): "];
      if (entry.winners.length) {
        parts.push(won ? "won at " : `#${entry.winners.join(", #")} won at `,
          node("span", { class: "winner-key" }, number(entry.keys[0])));
        if (won) {
          parts.push(...(entry.rival >= 0
            ? [` against #${entry.rival} at `, node("span", { class: "rival-key" }, number(entry.rival_key))]
            : [" with no rival"]));
        }
      } else {
        parts.push("nobody won");
      }
      parts.push(`; my own ${by} `, node("span", { class: "my-key" }, number(entry.mine)));
      if (entry.margin) {
        const held = entry.held.length ? "#" + entry.held.join(", #") : "nobody";
        parts.push(`; hysteresis ${number(entry.margin)} off ${held}`);
      }
      return [parts, won];
    }

    function whyNodes(record, team, robot, role) {
      const parts = [];
      let explained = false;
      for (const entry of record.why || []) {
        const step = team.steps[entry.step];
        const view = step && recordViews[step.kind];
        if (!view) continue;
        const [line, got] = view(entry, step, team, robot);
        explained = explained || got;
        parts.push(node("div", { class: `why ${got ? "won" : "lost"}`, dataset: { step: String(entry.step) } },
          `step ${entry.step}, `, line));
      }
      if (!explained) {
        const step = team.steps.find((s) => s.roles.includes(role));
        if (step) parts.push(node("div", { class: "why won" }, `${step.kind} step gives ${role} (${step.at})`));
      }
      return parts.length ? parts : ["—"];
    }

    // -------------------------------------------------------------- events and marks

    const list = document.getElementById("events");
    fill(list, events.length ? events.map((event, k) => node("li", {
      dataset: { frame: String(event.frame), k: String(k) },
      class: `kind-${event.kind === "goal" && event.own_goal ? "own_goal" : event.kind}`,
    }, `${clock(frames[event.frame].t)} ${describe(event)}`)) : node("li", {}, "no events"));
    list.addEventListener("click", (e) => {
      const li = e.target.closest("li[data-frame]");
      if (li) seek(Number(li.dataset.frame));
    });
    const markList = document.getElementById("marks");
    const longest = marks.reduce((a, m) => (a && a.seconds >= m.seconds ? a : m), null);
    document.getElementById("marks-summary").textContent = longest
      ? `${marks.length} stretch${marks.length === 1 ? "" : "es"} (marked in orange on the timeline); ` +
        `the longest ${longest.seconds.toFixed(2)} s, ${names[longest.side]}'s ${longest.role} from ${clock(frames[longest.start].t)}.`
      : "";
    fill(markList, marks.length ? marks.slice(0, 500).map((m) => node("li", {
      dataset: { frame: String(m.start) }, class: "warn",
    }, `${clock(frames[m.start].t)} ${names[m.side]}: ${m.role} held by ` +
      `#${m.players.join(" and #")} for ${m.seconds.toFixed(2)} s`))
      : node("li", {}, "none: every role meant for one robot had one"));
    markList.addEventListener("click", (e) => {
      const li = e.target.closest("li[data-frame]");
      if (li) seek(Number(li.dataset.frame));
    });

    function describe(event) {
      const side = names[event.side];
      if (event.kind === "goal") {
        const known = event.by !== undefined && event.by !== null;
        if (event.own_goal) {
          const by = known ? ` by ${names[event.by_side || event.side]} #${event.by}` : "";
          return `own goal${by}, for ${side} (${event.score.join(":")})`;
        }
        return `goal ${side}${known ? ` #${event.by}` : ""} (${event.score.join(":")})`;
      }
      if (event.kind === "pass") return `pass ${side} #${event.player} to #${event.to}`;
      if (event.kind === "free_ball") return `free ball to (${event.to.map((v) => v.toFixed(2)).join(", ")})`;
      if (event.kind === "shot_clock") return "shot clock: ball to the centre";
      if (event.kind === "fault") return `fault: ${side} #${event.player} ${event.fault === "mute" ? "falls silent" : "stops"}`;
      return event.kind;
    }

    let lastHighlighted = null;
    function highlightEvent(frame) {
      let current = null;
      for (const li of list.querySelectorAll("li[data-frame]")) {
        if (Number(li.dataset.frame) <= frame) current = li; else break;
      }
      if (current !== lastHighlighted) {
        if (lastHighlighted) lastHighlighted.classList.remove("current");
        if (current) current.classList.add("current");
        lastHighlighted = current;
      }
    }

    // -------------------------------------------------------------- controls

    function seek(frame) {
      state.frame = Math.max(0, Math.min(frames.length - 1, Math.round(frame)));
      draw();
    }

    function setPlaying(on) {
      state.playing = on;
      document.getElementById("play-icon").setAttribute("d", on ? "M3 2h4v12H3zM9 2h4v12H9z" : "M4 2v12l10-6z");
      if (on) { lastTime = null; requestAnimationFrame(tick); }
    }

    let lastTime = null, carried = 0;
    function tick(now) {
      if (!state.playing) return;
      if (lastTime !== null) {
        carried += ((now - lastTime) / 1000) * state.speed / rules.step;
        const whole = Math.floor(carried);
        if (whole > 0) {
          carried -= whole;
          if (state.frame + whole >= frames.length - 1) { seek(frames.length - 1); setPlaying(false); return; }
          seek(state.frame + whole);
        }
      }
      lastTime = now;
      requestAnimationFrame(tick);
    }

    const speeds = [0.25, 0.5, 1, 2, 4, 8];
    function setSpeed(value) {
      state.speed = value;
      document.getElementById("speed").value = String(value);
    }

    document.getElementById("play").onclick = () => setPlaying(!state.playing);
    document.getElementById("back").onclick = () => { setPlaying(false); seek(state.frame - 1); };
    document.getElementById("forward").onclick = () => { setPlaying(false); seek(state.frame + 1); };
    document.getElementById("speed").onchange = (e) => setSpeed(Number(e.target.value));
    document.getElementById("trails").onchange = (e) => { state.trails = e.target.checked; draw(); };
    document.getElementById("heat").onchange = (e) => { state.heat = e.target.checked; draw(); };
    scrubber.oninput = () => seek(Number(scrubber.value));
    timeline.onclick = (e) => {
      const rect = timeline.getBoundingClientRect();
      seek(((e.clientX - rect.left) / rect.width) * (frames.length - 1));
    };
    field.onclick = (e) => {
      const rect = field.getBoundingClientRect();
      const x = ((e.clientX - rect.left) / rect.width) * field.width;
      const y = ((e.clientY - rect.top) / rect.height) * field.height;
      select(robotAt(x, y));
    };
    document.addEventListener("keydown", (e) => {
      if (e.target.tagName === "SELECT" || e.target.tagName === "INPUT") return;
      const second = Math.round(1 / rules.step);
      const keys = {
        " ": () => setPlaying(!state.playing),
        ArrowLeft: () => { setPlaying(false); seek(state.frame - (e.shiftKey ? second : 1)); },
        ArrowRight: () => { setPlaying(false); seek(state.frame + (e.shiftKey ? second : 1)); },
        "[": () => setSpeed(speeds[Math.max(0, speeds.indexOf(state.speed) - 1)]),
        "]": () => setSpeed(speeds[Math.min(speeds.length - 1, speeds.indexOf(state.speed) + 1)]),
        Home: () => seek(0),
        End: () => seek(frames.length - 1),
        n: () => { const next = events.find((ev) => ev.frame > state.frame); if (next) seek(next.frame); },
        p: () => { const prev = [...events].reverse().find((ev) => ev.frame < state.frame); if (prev) seek(prev.frame); },
        Escape: () => select(-1),
      };
      if (keys[e.key]) { e.preventDefault(); keys[e.key](); }
    });

    function robotAt(x, y) {
      const r = rules.robot_radius * scale + 4;
      let best = -1, bestD = Infinity;
      frames[state.frame].robots.forEach(([rx, ry], i) => {
        const [cx, cy] = px(rx, ry);
        const d = Math.hypot(cx - x, cy - y);
        if (d < r && d < bestD) { best = i; bestD = d; }
      });
      return best;
    }

    function select(i) {
      state.selected = i = Number.isInteger(i) && i >= 0 && i < robots.length ? i : -1;
      if (i < 0) {
        fill(document.getElementById("panel"), node("h2", {}, "Robot"),
          node("p", { class: "hint" }, "Click a robot on the field."));
      }
      draw();
    }

    // -------------------------------------------------------------- for tests and consoles

    Object.assign(viewer, {
      header, frames: frames.length, events, marks,
      seek, select,
      frame: () => state.frame,
      state: () => ({ frame: state.frame, t: frames[state.frame].t, score: frames[state.frame].score,
                      ball: ballAt(state.frame), robots: frames[state.frame].robots }),
      role: (i) => roleOf(i, state.frame),
      record: (i) => decisions[state.frame][i],
      panelText: () => document.getElementById("panel").innerText,
      goalFrames: () => events.filter((e) => e.kind === "goal").map((e) => e.frame),
      canvasPoint: (x, y) => px(x, y),
      pixel: (x, y) => Array.from(ctx.getImageData(Math.round(x), Math.round(y), 1, 1).data),
      play: () => setPlaying(true), pause: () => setPlaying(false),
    });
    draw();
    return viewer;
  }

  function heatMap(frames, rules) {
    // where the ball was, over the whole match: 40 by 22 cells of the field
    const columns = 40, rows = 22, grid = new Float64Array(columns * rows);
    const L = rules.field_length, W = rules.field_width;
    for (const frame of frames) {
      const [x, y] = frame.ball;
      const c = Math.min(columns - 1, Math.max(0, Math.floor(((x + L / 2) / L) * columns)));
      const r = Math.min(rows - 1, Math.max(0, Math.floor(((W / 2 - y) / W) * rows)));
      grid[c * rows + r] += 1;
    }
    let top = 0;
    for (const v of grid) top = Math.max(top, v);
    return { grid, columns, rows, top: top || 1 };
  }

  function clock(t) {
    const minutes = Math.floor(t / 60), seconds = t - 60 * minutes;
    return `${String(minutes).padStart(2, "0")}:${seconds.toFixed(1).padStart(4, "0")}`;
  }
})();
