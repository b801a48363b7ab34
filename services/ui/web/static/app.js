// Word2Wave operator page: one shared draft, drawn on an offline map, edited by several people.
"use strict";

// each command's name, colour, icon and drawing, from the language's registry (/api/commands)
const KINDS = {}, ALIASES = {}, UNKNOWN_KIND = { name: "command", color: "#607d8b", icon: "?", arc: false };
const kindOf = (symbol) => KINDS[symbol] || UNKNOWN_KIND;
async function loadCommands() {
  for (const c of await api("GET", "/api/commands")) { KINDS[c.symbol] = c; c.aliases.forEach((a) => { ALIASES[a] = c.symbol; }); }
}
// one button per format the planner writes (/api/exports), before the "unapproved copy" box
async function loadExports() {
  const formats = await api("GET", "/api/exports"), row = document.querySelector(".exports");
  row.querySelectorAll("a[data-format]").forEach((a) => a.remove());
  for (const f of formats) {
    const a = document.createElement("a");
    Object.assign(a, { className: "button", textContent: f.label }); a.dataset.format = f.name;
    row.insertBefore(a, $("unapproved-box"));
  }
  updateButtons();
}
// the ink of a command's map icon: white or dark, whichever stands out more from its colour (WCAG)
function inkOn(hex) {
  const lin = (c) => { c /= 255; return c <= 0.03928 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4; };
  const n = parseInt(hex.slice(1), 16), l = 0.2126 * lin(n >> 16) + 0.7152 * lin((n >> 8) & 255) + 0.0722 * lin(n & 255);
  return (1.05 / (l + 0.05)) >= ((l + 0.05) / (0.017 + 0.05)) ? "#fff" : "#1b2430";
}
const $ = (id) => document.getElementById(id);
const state = { draft: null, history: new Map(), more: false, services: [], layers: [], layerControl: null, path: null,
                decor: null, operator: localStorage.getItem("w2w.operator") || "", ws: null, busy: false,
                // the version (and its tokens) the operator started editing the token line from
                editBase: null, editBaseTokens: null, conflict: null, speaking: new Map(), plannerUp: null,
                heard: null,  // the last final transcript put in the text box, as heard
                // the translator's doubts about the tokens it gave (command index -> reason), each to be
                // confirmed by the operator before approval; they belong to those tokens only
                doubts: { tokens: null, items: new Map() } };

function openDoubts(tokens) {
  if (state.doubts.tokens !== tokens) return [];
  return [...state.doubts.items].filter(([, d]) => !d.confirmed).map(([i]) => i);
}

// ---------------------------------------------------------------- messages -------------
function showError(text) { const b = $("banner"); b.className = ""; b.textContent = text; b.hidden = false; delete b.dataset.ask; }
function showInfo(text) { const b = $("banner"); b.className = "info"; b.textContent = text; b.hidden = false; delete b.dataset.ask; }
$("banner").addEventListener("click", () => { $("banner").hidden = true; });
window.addEventListener("error", (e) => showError(`page error: ${e.message}`));

async function api(method, path, body) {
  let r;
  try {
    r = await fetch(path, { method, headers: { "content-type": "application/json" },
                            body: body === undefined ? undefined : JSON.stringify(body) });
  } catch (e) { throw new Error(`the UI service cannot be reached (${e.message})`); }
  const text = await r.text();
  let data = null;
  try { data = text ? JSON.parse(text) : null; } catch (e) { data = { detail: text }; }
  if (r.status === 401 && path !== "/api/login" && path !== "/api/me") signIn(data && data.detail);
  if (!r.ok) {
    let detail = data && (data.detail ?? data.error ?? data.message);
    if (Array.isArray(detail)) detail = detail.map((d) => `${(d.loc || []).slice(1).join(".")}: ${d.msg}`).join("; ");
    const err = new Error(detail || `${method} ${path} failed (${r.status})`);
    err.status = r.status; err.data = data; throw err;
  }
  return data;
}

function author() { return state.operator || "operator"; }

// ---------------------------------------------------------------- map ------------------
const map = L.map("map", { zoomControl: true, attributionControl: false, worldCopyJump: true }).setView([38.8, -75.15], 12);
L.control.scale({ metric: true, imperial: false }).addTo(map);
const Readout = L.Control.extend({ onAdd() { const d = L.DomUtil.create("div", "readout"); d.id = "readout"; d.textContent = "—"; return d; } });
new Readout({ position: "bottomright" }).addTo(map);
map.on("mousemove", (e) => { $("readout").textContent = `${e.latlng.lat.toFixed(5)}, ${e.latlng.lng.toFixed(5)}`; });
const base = L.layerGroup().addTo(map);
const grid = L.layerGroup().addTo(map);
const area = L.layerGroup().addTo(map);  // the operating area (geofence) and the home point
// Natural Earth's 1:50 m coastline is off by up to a kilometre or so near shore: say so on the map
const CoastNote = L.Control.extend({ onAdd() {
  const d = L.DomUtil.create("div", "coast-note"); d.id = "coast-note";
  d.textContent = "Coastline: Natural Earth 1:50 m, coarse (errors of ~1 km near shore): not for navigation";
  return d; } });
new CoastNote({ position: "bottomleft" }).addTo(map);

async function loadCoast() {
  try {
    const topo = await (await fetch("/vendor/world-atlas/land-50m.json")).json();
    L.geoJSON(topojson.feature(topo, topo.objects.land), {
      style: { className: "coast", weight: 1, fillOpacity: 1 }, interactive: false,
    }).addTo(base);
  } catch (e) { showError(`coastline not loaded: ${e.message}`); }
}
function drawGraticule() {
  grid.clearLayers();
  const b = map.getBounds(), span = Math.max(b.getNorth() - b.getSouth(), 1e-6);
  const step = [30, 10, 5, 2, 1, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001, 0.0005].find((s) => span / s >= 4) || 0.0005;
  const style = { className: "graticule", weight: 0.6, interactive: false };
  for (let lat = Math.ceil(b.getSouth() / step) * step; lat <= b.getNorth(); lat += step)
    L.polyline([[lat, b.getWest()], [lat, b.getEast()]], style).addTo(grid);
  for (let lon = Math.ceil(b.getWest() / step) * step; lon <= b.getEast(); lon += step)
    L.polyline([[b.getSouth(), lon], [b.getNorth(), lon]], style).addTo(grid);
}
map.on("moveend", drawGraticule);

function bearing(a, b) {
  const r = Math.PI / 180, y = Math.sin((b[1] - a[1]) * r) * Math.cos(b[0] * r);
  const x = Math.cos(a[0] * r) * Math.sin(b[0] * r) - Math.sin(a[0] * r) * Math.cos(b[0] * r) * Math.cos((b[1] - a[1]) * r);
  return (Math.atan2(y, x) / r + 360) % 360;
}
function metres(a, b) {
  const r = Math.PI / 180, dlat = (b[0] - a[0]) * r, dlon = (b[1] - a[1]) * r;
  const h = Math.sin(dlat / 2) ** 2 + Math.cos(a[0] * r) * Math.cos(b[0] * r) * Math.sin(dlon / 2) ** 2;
  return 2 * 6371008.8 * Math.asin(Math.sqrt(h));
}

// The area the planner checks the path against, and home (the start: launch and recovery).
function drawArea(plan) {
  area.clearLayers();
  const rings = (plan && plan.area) || [], polygons = new Map();
  for (const r of rings) {
    if (!polygons.has(r.polygon)) polygons.set(r.polygon, []);
    polygons.get(r.polygon).push(r.lat.map((lat, k) => [lat, r.lon[k]]));  // outline first, then its holes
  }
  for (const latlngs of polygons.values()) {
    L.polygon(latlngs, { className: "geofence", weight: 2, dashArray: "6 4", fillOpacity: 0.04, interactive: false }).addTo(area);
  }
  $("map").dataset.geofenceRings = String(rings.length);
  if (plan && plan.home) {
    L.marker([plan.home.lat, plan.home.lon], { icon: L.divIcon({ className: "", html: '<div class="w2w-home" style="width:18px;height:18px">⌂</div>', iconSize: [18, 18], iconAnchor: [9, 26] }),
                                               title: "home: launch and recovery (the start)", keyboard: false, interactive: false }).addTo(area);
  }
}

function clearMission() {
  for (const l of state.layers) { map.removeLayer(l.group); }
  if (state.layerControl) { map.removeControl(state.layerControl); state.layerControl = null; }
  if (state.path) { map.removeLayer(state.path); state.path = null; }
  if (state.decor) { map.removeLayer(state.decor); state.decor = null; }
  state.layers = [];
}

function drawMission(draft) {
  clearMission();
  const plan = draft.plan, wps = plan ? plan.waypoints : [];
  const commands = parseTokens(draft.tokens);
  const own = commands.map(() => []);
  wps.forEach((w) => own[w.command] && own[w.command].push(w));
  const all = wps.map((w) => [w.lat, w.lon]);
  state.path = L.polyline(all, { color: "#ffffff", weight: 1, opacity: 0.5, dashArray: "4 4", interactive: false }).addTo(map);
  state.decor = L.layerGroup().addTo(map);
  const overlays = {};
  let prev = null;
  commands.forEach((cmd, i) => {
    const k = kindOf(cmd.kind), pts = own[i].map((w) => [w.lat, w.lon]);
    const group = L.layerGroup();
    const line = pts.length ? (prev ? [prev, ...pts] : pts) : [];
    let poly = null;
    if (line.length > 1) { poly = L.polyline(line, { color: k.color, weight: 3, opacity: 0.9 }).addTo(group); }
    const anchor = pts.length ? pts[pts.length - 1] : prev;
    let marker = null;
    if (anchor) {
      // a move's end point can be dragged: its bearing and distance follow (items.js)
      const lay = layoutOf(cmd.kind), drag = !!(lay && lay.leg) && pts.length > 0 && prev !== null;
      marker = L.marker(anchor, { icon: L.divIcon({ className: `w2w-cmd${drag ? " w2w-drag" : ""}`, html: `<div class="w2w-icon" style="background:${k.color};--ink:${inkOn(k.color)};width:22px;height:22px">${k.icon}</div>`, iconSize: [22, 22] }),
                                  title: `${i + 1} ${cmd.text}`, keyboard: true, draggable: drag }).addTo(group);
      marker.bindTooltip(`${i + 1}. ${cmd.text}${drag ? " (drag to move its end)" : ""}`);
      marker.on("click", () => selectItem(i));
      marker.on("keydown", (e) => { if (e.originalEvent.key === "Enter" || e.originalEvent.key === " ") { e.originalEvent.preventDefault(); selectItem(i); } });
      if (drag) { const from = prev; marker.on("dragend", () => dragMove(i, from, marker.getLatLng())); }
    }
    const entry = { index: i, group, poly, marker, kind: cmd.kind, points: line };
    if (poly) poly.on("click", () => selectItem(i));  // a click on a command's line selects its item too
    for (const l of [poly, marker]) {
      if (!l) continue;
      l.on("mouseover", () => highlight(i, true));
      l.on("mouseout", () => highlight(i, false));
    }
    group.addTo(map);
    if (marker) {  // its element exists once on the map: Tab reaches it, Enter selects its item
      const el = marker.getElement();
      el.dataset.index = String(i);
      el.setAttribute("aria-label", `command ${i + 1}, ${k.name}${marker.options.draggable ? " (its end point: arrow keys move it)" : ""}: select its item`);
      if (marker.options.draggable) el.addEventListener("keydown", (e) => nudgeMove(e, i, marker, line[0]));
    }
    state.layers.push(entry);
    overlays[`<span class="layer-name" data-index="${i}">${i + 1} ${k.name}</span>`] = group;
    if (pts.length) prev = pts[pts.length - 1];
  });
  // numbered waypoints (arcs only at their ends) and direction arrows on the legs
  wps.forEach((w, n) => {
    const c = commands[w.command];
    const arc = c && kindOf(c.kind).arc;
    const ends = n === 0 || n === wps.length - 1 || wps[n - 1].command !== w.command || wps[n + 1].command !== w.command;
    if (!arc || ends) {
      L.marker([w.lat, w.lon], { icon: L.divIcon({ className: "w2w-wp", html: String(n + 1), iconSize: [16, 12], iconAnchor: [-4, 14] }),
                                 interactive: false, keyboard: false }).addTo(state.decor);
    }
    if (n > 0 && !arc) {
      const a = [wps[n - 1].lat, wps[n - 1].lon], b = [w.lat, w.lon];
      if (metres(a, b) > 1) {
        const mid = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2], deg = bearing(a, b) - 90;
        L.marker(mid, { icon: L.divIcon({ className: "w2w-arrow", html: `<div style="transform:rotate(${deg}deg)">➤</div>`, iconSize: [14, 14] }),
                        interactive: false, keyboard: false }).addTo(state.decor);
      }
    }
  });
  state.layerControl = L.control.layers(null, overlays, { collapsed: false }).addTo(map);
  drawArea(plan);
  $("map").dataset.pathVertices = String(all.length);
  $("map").dataset.commandLayers = String(state.layers.length);
}

// The keyboard's drag: an arrow key moves a move's end point 10 pixels that way (Shift: 1 pixel),
// and its bearing and distance follow as they do for a drag. The map itself does not pan.
function nudgeMove(e, i, marker, from) {
  const step = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] }[e.key];
  if (!step) return;
  e.preventDefault(); e.stopPropagation();
  const px = e.shiftKey ? 1 : 10, p = map.latLngToContainerPoint(marker.getLatLng());
  const to = map.containerPointToLatLng([p.x + step[0] * px, p.y + step[1] * px]);
  marker.setLatLng(to);
  dragMove(i, from, to);
}

function fitMission() {
  if (state.path && state.path.getLatLngs().length) map.fitBounds(state.path.getBounds().pad(0.15), { maxZoom: 18 });
}

function highlight(i, on) {
  const l = state.layers[i];
  if (l && l.poly) l.poly.setStyle({ weight: on ? 7 : 3 });
  if (l && l.marker && l.marker._icon) l.marker._icon.firstChild.classList.toggle("hl", on);
  const chip = document.querySelector(`.chip[data-index="${i}"]`);
  if (chip) chip.classList.toggle("hl", on);
  const row = document.querySelector(`#items li[data-index="${i}"]`);
  if (row) row.classList.toggle("hl", on);
  profileHighlight(i, on);
}

// Enter or Space on a focusable element that is not a button does its click (chips, checks, items).
function pressable(el, action) {
  el.tabIndex = 0; el.setAttribute("role", "button");
  el.addEventListener("click", action);
  el.addEventListener("keydown", (e) => { if (e.key === "Enter" || e.key === " ") { e.preventDefault(); action(); } });
}

// ---------------------------------------------------------------- tokens ---------------
function parseTokens(tokens) {
  const out = [];
  for (const m of (tokens || "").matchAll(/\[\s*([A-Za-z]+)\s*:[^\]]*\]/g)) out.push({ kind: ALIASES[m[1]] || m[1], text: m[0] });
  return out;
}

// Command-level changes, for "who changed what" and for re-applying an edit on top of another.
function commandsOf(tokens) { return parseTokens(tokens).map((c) => c.text.replace(/\s+/g, " ")); }

// The edits that turn list a into list b: [{start, end, insert}] over a's indices (longest common subsequence).
function hunks(a, b) {
  const n = a.length, m = b.length, L = Array.from({ length: n + 1 }, () => new Array(m + 1).fill(0));
  for (let i = n - 1; i >= 0; i--) for (let j = m - 1; j >= 0; j--) L[i][j] = a[i] === b[j] ? L[i + 1][j + 1] + 1 : Math.max(L[i + 1][j], L[i][j + 1]);
  const out = []; let i = 0, j = 0, cur = null;
  while (i < n || j < m) {
    if (i < n && j < m && a[i] === b[j]) { if (cur) { out.push(cur); cur = null; } i++; j++; }
    else if (j < m && (i === n || L[i][j + 1] >= L[i + 1][j])) { cur = cur || { start: i, end: i, insert: [] }; cur.insert.push(b[j]); j++; }
    else { cur = cur || { start: i, end: i, insert: [] }; i++; cur.end = i; }
  }
  if (cur) out.push(cur);
  return out;
}

function describeChange(fromTokens, toTokens) {
  const a = commandsOf(fromTokens), parts = [];
  for (const h of hunks(a, commandsOf(toTokens))) {
    const gone = a.slice(h.start, h.end).join(" "), added = h.insert.join(" ");
    parts.push(gone && added ? `changed ${gone} to ${added}` : added ? `added ${added}` : `removed ${gone}`);
  }
  return parts.join("; ") || "the same commands";
}

// Apply both sides' changes to base; where both changed the same commands, mine is kept and counted.
function merge3(baseTokens, mineTokens, theirTokens) {
  const base = commandsOf(baseTokens);
  const all = [...hunks(base, commandsOf(mineTokens)).map((h) => ({ ...h, mine: true })),
               ...hunks(base, commandsOf(theirTokens)).map((h) => ({ ...h, mine: false }))]
    .sort((x, y) => x.start - y.start || x.end - y.end);
  const clash = (x, y) => (x.start < y.end && y.start < x.end) || (x.start === x.end && y.start === y.end && x.start === y.start)
    || (x.start === x.end && y.start < x.start && x.start < y.end) || (y.start === y.end && x.start < y.start && y.start < x.end);
  const clusters = [];
  for (const h of all) {
    const last = clusters[clusters.length - 1];
    if (last && last.some((g) => clash(g, h))) last.push(h); else clusters.push([h]);
  }
  const out = []; let pos = 0, conflicts = 0;
  for (const c of clusters) {
    const start = Math.min(...c.map((h) => h.start)), end = Math.max(...c.map((h) => h.end));
    out.push(...base.slice(pos, start));
    const mine = c.filter((h) => h.mine), theirs = c.filter((h) => !h.mine);
    const same = mine.length === 1 && theirs.length === 1 && JSON.stringify([mine[0].start, mine[0].end, mine[0].insert])
      === JSON.stringify([theirs[0].start, theirs[0].end, theirs[0].insert]);
    const take = mine.length && theirs.length && !same ? (conflicts++, mine) : same ? mine : c;
    let p = start;
    for (const h of take) { out.push(...base.slice(p, h.start), ...h.insert); p = h.end; }
    out.push(...base.slice(p, end));
    pos = end;
  }
  out.push(...base.slice(pos));
  return { tokens: out.join(" "), conflicts };
}

function renderChips(draft, confidence) {
  const box = $("chips");
  box.replaceChildren();
  parseTokens(draft.tokens).forEach((c, i) => {
    const s = document.createElement("span");
    s.className = "chip"; s.dataset.index = String(i); s.textContent = c.text;
    s.style.setProperty("--c", kindOf(c.kind).color);
    if (confidence && confidence[i] !== undefined && confidence[i] < 0.8) {
      s.classList.add("weak"); s.title = `translator confidence ${(confidence[i] * 100).toFixed(0)} %`;
    }
    s.addEventListener("mouseenter", () => highlight(i, true));
    s.addEventListener("mouseleave", () => highlight(i, false));
    s.addEventListener("focus", () => highlight(i, true));
    s.addEventListener("blur", () => highlight(i, false));
    pressable(s, () => { selectItem(i); focusCommand(i); });
    s.title = `command ${i + 1}: Enter shows it on the map`;
    box.appendChild(s);
    const doubt = state.doubts.tokens === draft.tokens ? state.doubts.items.get(i) : null;
    if (doubt) {
      s.classList.add(doubt.confirmed ? "confirmed" : "doubt");
      s.title = `translator unsure: ${doubt.reason}`;
      if (!doubt.confirmed) {
        const b = document.createElement("button");
        b.className = "confirm"; b.type = "button"; b.textContent = `confirm ${i + 1}`;
        b.setAttribute("aria-label", `confirm command ${i + 1}, ${c.text}: the translator is unsure (${doubt.reason})`);
        b.title = doubt.reason;
        b.addEventListener("click", () => { doubt.confirmed = true; renderChips(draft, confidence); updateButtons(); });
        box.appendChild(b);
      }
    }
  });
}

function focusCommand(i) {
  const l = state.layers[i];
  if (!l || !l.points.length) { fitMission(); return; }
  map.fitBounds(L.latLngBounds(l.points).pad(0.5), { maxZoom: 19 });
  highlight(i, true); setTimeout(() => highlight(i, false), 1500);
}

// ---------------------------------------------------------------- panels ---------------
function renderChecks(plan) {
  const ul = $("checks");
  ul.replaceChildren();
  const checks = (plan && plan.checks) || [];
  const errors = checks.filter((c) => c.level === "error").length;
  $("check-count").textContent = checks.length ? `${errors} error(s), ${checks.length - errors} warning(s)` : "";
  if (!checks.length) {
    const li = document.createElement("li"); li.className = "none"; li.textContent = "all checks pass"; ul.appendChild(li); return;
  }
  for (const c of checks) {
    const li = document.createElement("li");
    li.className = c.level; li.dataset.code = c.code;
    li.innerHTML = `<span class="lvl ${c.level}" aria-hidden="true"></span><span class="check-text"></span>`;
    li.lastChild.textContent = `${c.level}: ${c.code}: ${c.message}`;
    const go = () => { if (c.command === null) fitMission(); else { selectItem(c.command); focusCommand(c.command); } };
    pressable(li.lastChild, go);  // the list item keeps its role; its text is the control
    li.addEventListener("click", (e) => { if (e.target === li) go(); });
    ul.appendChild(li);
  }
}

// A range of depths or altitudes in the operator's units; a "range" that is the surface alone says so.
function zRange(r, what) {
  if (!r) return "—";
  if (what === "depth" && r[0] === 0 && r[1] === 0) return "surface only";
  return r[0] === r[1] ? units.length(r[0]) : `${units.length(r[0])} – ${units.length(r[1])}`;
}

function renderStats(plan) {
  const dl = $("stats"); dl.replaceChildren();
  if (!plan) return;
  const s = plan.stats, env = plan.vehicle;
  const speeds = (plan.legs || []).filter((l) => l.length_m > 0).map((l) => l.speed_mps);
  const rows = [["length", units.distance(s.path_length_m)], ["duration", fmtDuration(s.duration_s)],
    ["waypoints", String(s.waypoint_count)],
    ["speed", speeds.length ? (Math.min(...speeds) === Math.max(...speeds) ? units.speed(speeds[0]) : `${units.speed(Math.min(...speeds))} – ${units.speed(Math.max(...speeds))}`) : "—"],
    ["depth", zRange(s.depth_range_m, "depth")],
    ["altitude", s.altitude_range_m ? `${zRange(s.altitude_range_m, "altitude")} above seabed` : "—"]];
  if (env) {
    rows.push(["endurance", `${Math.round(env.endurance_used * 100)} % of ${fmtDuration(env.usable_endurance_s)} usable `
      + `(${fmtDuration(env.endurance_s)} less reserve)`]);
  }
  for (const [k, v] of rows) {
    const dt = document.createElement("dt"); dt.textContent = k; const dd = document.createElement("dd"); dd.textContent = v;
    dd.dataset.stat = k; dl.append(dt, dd);
    if (k === "endurance" && env.endurance_used > 1) dd.classList.add("over");
  }
}

function label(v) {
  let what = v.action === "undo" ? `undo (back to v${v.restores})` : v.action === "redo" ? `redo (v${v.restores})`
    : v.text ? `translated “${v.text.slice(0, 60)}${v.text.length > 60 ? "…" : ""}”` : "edited the tokens";
  if (v.base_version === null) what += " (sent without a base version: last writer wins)";
  if (v.approved) what += ` · approved by ${v.approved_by}`;
  return what;
}

function renderHistory() {
  const ol = $("history"); ol.replaceChildren();
  const versions = [...state.history.values()].sort((a, b) => b.version - a.version);
  for (const v of versions) {
    const li = document.createElement("li");
    li.value = v.version; li.dataset.version = String(v.version);
    if (state.draft && v.version === state.draft.version) li.className = "current";
    const when = new Date(v.changed_at_s * 1000).toLocaleTimeString();
    li.innerHTML = `<b></b> · ${when} · <span></span><div class="tok"></div>`;
    li.querySelector("b").textContent = v.author; li.querySelector("span").textContent = label(v);
    li.querySelector(".tok").textContent = v.tokens;
    ol.appendChild(li);
  }
  $("history-more").hidden = !state.more;
  const d = state.draft;
  $("undo").disabled = !d || d.undo_to == null;
  $("redo").disabled = !d || d.redo_to == null;
  $("undo").title = $("undo").disabled ? "nothing to undo" : `undo: back to v${d.undo_to} (Ctrl+Z)`;
  $("redo").title = $("redo").disabled ? "nothing to redo" : `redo: v${d.redo_to} again (Ctrl+Shift+Z)`;
}

function updateButtons() {
  const d = state.draft, plan = d && d.plan;
  const errors = plan ? plan.checks.filter((c) => c.level === "error").length : 1;
  const unsure = d ? openDoubts(d.tokens).length : 0;
  $("approve").disabled = !d || errors > 0 || d.approved || unsure > 0;
  $("approve").title = !d ? "no mission yet" : errors ? `${errors} error check(s) must be fixed first`
    : d.approved ? `approved by ${d.approved_by}`
    : unsure ? `confirm the ${unsure} command(s) the translator is unsure of first` : "approve this version";
  $("upload").disabled = !d || !d.approved;
  // an unapproved version is exported only when asked for, and the file then says so
  $("unapproved-box").hidden = !d || d.approved;
  const allowed = d && (d.approved || $("export-unapproved").checked);
  document.querySelectorAll(".exports a").forEach((a) => {
    if (allowed) {
      a.href = `/api/export/${a.dataset.format}?version=${d.version}${d.approved ? "" : "&unapproved=1"}`;
      a.removeAttribute("aria-disabled"); a.title = d.approved ? `approved by ${d.approved_by}` : `version ${d.version} is not approved: marked as such`;
    } else {
      a.removeAttribute("href"); a.setAttribute("aria-disabled", "true");
      a.title = d ? `version ${d.version} is not approved: approve it, or tick “unapproved copy”` : "no mission yet";
    }
  });
}

function applyDraft(d, confidence) {
  if (d === null) { clearDraft(); return; }
  if (state.draft && d.store_id !== state.draft.store_id) {
    // the planner started on another database: its numbering is the truth now, not "late"
    clearDraft(); loadHistory();
  }
  const fresh = !state.draft || state.draft.tokens !== d.tokens;
  state.history.set(d.version, { ...d, plan: null });  // the history needs no plans: only the current one is kept
  if (state.draft && d.version < state.draft.version) { renderHistory(); return; }
  state.draft = d;
  try {
    if (state.editBase === null) $("tokens").value = d.tokens;  // never over what the operator is typing
    else if (!state.conflict && d.version !== state.editBase) {
      $("token-stale").textContent = `${d.author} changed the draft to v${d.version} while you were editing `
        + `(${describeChange(state.editBaseTokens, d.tokens)}); Enter will ask what to do.`;
      $("token-stale").hidden = false;
    }
    renderChips(d, confidence);
    renderItems(d);
    drawMission(d);
    w2wVehicle.redrawn();
    renderChecks(d.plan); renderStats(d.plan); renderProfile(d.plan); renderHistory(); updateButtons();
    const own = state.keepView;
    state.keepView = false;
    if (fresh && !own) fitMission();  // not after this page's own row edit or drag: the view stays
  } catch (e) { showError(`could not draw version ${d.version}: ${e.message}`); }
}

function clearDraft() {
  state.draft = null; state.history.clear(); state.more = false;
  clearMission(); drawArea(null); $("chips").replaceChildren(); renderItems(null);
  if (state.editBase === null) $("tokens").value = "";
  $("checks").replaceChildren(); $("check-count").textContent = "";
  renderStats(null); renderProfile(null); renderHistory(); updateButtons();
}

// ---------------------------------------------------------------- actions --------------
function currentVersion() { return state.draft ? state.draft.version : 0; }

function countText() {
  const box = $("text"), max = Number(box.maxLength) > 0 ? box.maxLength : null, n = box.value.length;
  $("text-count").textContent = max ? `${n.toLocaleString("en")} / ${max.toLocaleString("en")} characters${n >= max ? ": the limit" : ""}` : "";
  $("text-count").classList.toggle("full", !!max && n >= max);
}

async function translate() {
  const text = $("text").value.trim(), max = $("text").maxLength;
  if (!text) { showError("type a mission first, e.g. “Start at 38.7969 N, 75.1538 W … end at …”"); return; }
  if (max > 0 && text.length > max) {
    showError(`the mission text is ${text.length.toLocaleString("en")} characters; a translation takes at most ${max.toLocaleString("en")}: shorten it or split the mission`);
    return;
  }
  $("translate").disabled = true; $("banner").hidden = true;
  const base = currentVersion(), baseTokens = state.draft ? state.draft.tokens : "";
  try {
    // the recogniser's words as they were heard (not edited since): its doubts are asked for
    const r = await api("POST", "/api/translate", { text, author: author(), translator: $("translator").value || null,
                                                     base_version: base, from_speech: text === state.heard });
    state.doubts = { tokens: r.draft.tokens,
                     items: new Map((r.uncertain || []).map((d) => [d.index, { reason: d.reason, confirmed: false }])) };
    applyDraft(r.draft, r.confidence);
    const unsure = openDoubts(r.draft.tokens).length;
    showInfo(`translated by ${r.translator} into version ${r.draft.version}` +
             (unsure ? `; the translator is unsure of ${unsure} command(s): check and confirm each marked one` : ""));
  } catch (e) {
    if (e.status === 409) showConflict({ kind: "translate", baseTokens, mine: e.data.tokens, text, body: e.data });
    else showError(`translation failed: ${e.message}`);
  } finally { $("translate").disabled = false; }
}

function startEdit() {
  if (state.editBase !== null) return;
  state.editBase = currentVersion(); state.editBaseTokens = state.draft ? state.draft.tokens : "";
}
function endEdit() {
  state.editBase = null; state.editBaseTokens = null; $("token-stale").hidden = true;
  if (state.draft) $("tokens").value = state.draft.tokens;
}

async function replan() {
  const tokens = $("tokens").value.trim();
  $("token-error").hidden = true;
  if (state.draft && tokens === state.draft.tokens) { endEdit(); state.keepView = false; return; }
  // this line was already refused and is waiting for the operator's choice (Enter, then blur: two events)
  if (state.conflict && state.conflict.mine === tokens) return;
  const base = state.editBase ?? currentVersion(), baseTokens = state.editBaseTokens ?? (state.draft ? state.draft.tokens : "");
  try {
    const d = await api("POST", "/api/plan", { tokens, author: author(), base_version: base });
    endEdit(); applyDraft(d);
  } catch (e) {
    state.keepView = false;
    if (e.status === 409) showConflict({ kind: "edit", baseTokens, mine: tokens, body: e.data });
    else { $("token-error").textContent = e.message; $("token-error").hidden = false; caretTo(e.message); }
  }
}

// A parse error names a column ("at column 12: …"): put the caret there in the token line.
function caretTo(message) {
  const m = /at column (\d+)/.exec(message || "");
  if (!m) return;
  const box = $("tokens"), at = Math.min(Number(m[1]) - 1, box.value.length);
  box.focus(); box.setSelectionRange(at, at);
}

// ---------------------------------------------------------------- conflicts ------------
// Someone changed the draft after the version this page's change was made on: nothing was
// saved. Say who changed what, and offer to drop ours or to apply it on top of theirs.
function showConflict(c) {
  const b = c.body, cur = b.current;
  state.conflict = c;
  $("token-stale").hidden = true;
  if (cur) applyDraft(cur);
  const who = (b.authors && b.authors.length ? b.authors : [b.changed_by || "someone"]).join(", ");
  const what = cur ? describeChange(c.baseTokens, cur.tokens) : "cleared it";
  const doing = { edit: "editing", translate: "translating", undo: "about to undo", redo: "about to redo" }[c.kind];
  let text = `${who} changed the draft while you were ${doing} (now v${b.current_version}${cur ? `, ${label(cur)}` : ""}): ${what}. `
    + `Your ${c.kind === "edit" ? "edit" : c.kind} was not saved.`;
  if (c.mine !== null && c.mine !== undefined) {
    const m = merge3(c.baseTokens, c.mine, cur ? cur.tokens : "");
    c.merged = m.tokens;
    if (m.conflicts) text += ` You both changed the same command${m.conflicts > 1 ? "s" : ""}: re-applying keeps yours there.`;
  }
  $("conflict-text").textContent = text;
  $("conflict").hidden = false;
}

function hideConflict() { state.conflict = null; $("conflict").hidden = true; }

function reloadTheirs() { hideConflict(); endEdit(); }

async function reapplyMine() {
  const c = state.conflict;
  if (!c) return;
  const base = c.body.current_version;
  hideConflict();
  try {
    const d = c.kind === "undo" || c.kind === "redo"
      ? await api("POST", `/api/${c.kind}`, { author: author(), base_version: base })
      : await api("POST", "/api/plan", { tokens: c.merged, author: author(), text: c.text || null, base_version: base });
    endEdit(); applyDraft(d);
  } catch (e) {
    if (e.status === 409) showConflict({ ...c, baseTokens: c.body.current ? c.body.current.tokens : "", mine: c.merged ?? null, body: e.data });
    else showError(`not saved: ${e.message}`);
  }
}

function confirmAction(text) {
  return new Promise((resolve) => {
    const dlg = $("confirm");
    $("confirm-text").textContent = text;
    dlg.onclose = () => resolve(dlg.returnValue === "ok");
    dlg.showModal();
  });
}

async function approve() {
  const d = state.draft;
  if (!d || $("approve").disabled) return;
  if (!(await confirmAction(`Approve version ${d.version} (${d.plan.stats.waypoint_count} waypoints, ${fmtDuration(d.plan.stats.duration_s)}) as ${author()}?`))) return;
  try { await api("POST", "/api/approve", { version: d.version, author: author() }); showInfo(`version ${d.version} approved`); }
  catch (e) { showError(`not approved: ${e.data && e.data.error ? e.data.error : e.message}`); }
}

async function upload() {
  const d = state.draft;
  if (!d || $("upload").disabled) return;
  const to = $("vehicle-url").value.trim() || null;
  if (!(await confirmAction(`Upload approved version ${d.version} to ${to || "the vehicle service's vehicle"}?`))) return;
  try { const s = await api("POST", "/api/upload", { version: d.version, author: author(), to }); showUpload(s); }
  catch (e) { showError(`upload refused: ${e.data && e.data.message ? e.data.message : e.message}`); }
}

function showUpload(s) {
  const bar = $("upload-progress"); bar.hidden = false; bar.value = s.progress;
  $("upload-status").textContent = `v${s.version}: ${s.state}${s.result ? ` (${s.result})` : ""} — ${s.message}`;
  if (s.state === "failed") showError(`upload failed: ${s.message}`);
}

// Undo and redo are shared: each makes a new version for everyone (the planner keeps the path).
async function step(kind) {
  const d = state.draft;
  if (!d || (kind === "undo" ? d.undo_to : d.redo_to) == null) return;
  try { applyDraft(await api("POST", `/api/${kind}`, { author: author(), base_version: d.version })); }
  catch (e) {
    if (e.status === 409) showConflict({ kind, baseTokens: d.tokens, mine: null, body: e.data });
    else showError(`${kind} failed: ${e.message}`);
  }
}

// ---------------------------------------------------------------- speech ---------------
let capture = null;
async function toggleMic() {
  if (capture) { stopCapture(); return; }
  const asr = state.services.find((s) => s.service === "asr");
  if (!asr) { showError("no speech service is running"); return; }
  if (asr.state === "no_model" || asr.state === "degraded") { showError(`speech input unavailable: ${asr.detail}`); return; }
  try {
    const stream = await navigator.mediaDevices.getUserMedia({ audio: true });
    const ctx = new AudioContext(); const src = ctx.createMediaStreamSource(stream);
    const node = ctx.createScriptProcessor(4096, 1, 1); const id = `mic-${Date.now()}`; let seq = 0;
    node.onaudioprocess = (e) => sendAudio(id, seq++, e.inputBuffer.getChannelData(0), ctx.sampleRate, false);
    src.connect(node); node.connect(ctx.destination);
    capture = { stream, ctx, node, id, seq: () => seq };
    $("mic").textContent = "■ Stop"; $("speech").textContent = "listening…";
  } catch (e) { showError(`microphone: ${e.message}`); }
}
function stopCapture() {
  sendAudio(capture.id, capture.seq(), new Float32Array(0), capture.ctx.sampleRate, true);
  capture.stream.getTracks().forEach((t) => t.stop()); capture.node.disconnect(); capture.ctx.close(); capture = null;
  $("mic").textContent = "● Speak"; $("speech").textContent = "";
}
function sendAudio(id, seq, f32, rate, final) {
  if (!state.ws || state.ws.readyState !== 1) return;
  const pcm = new Int16Array(f32.length);
  for (let i = 0; i < f32.length; i++) pcm[i] = Math.max(-32768, Math.min(32767, f32[i] * 32768));
  let bin = ""; const bytes = new Uint8Array(pcm.buffer);
  for (let i = 0; i < bytes.length; i++) bin += String.fromCharCode(bytes[i]);
  state.ws.send(JSON.stringify({ type: "audio", operator: author(), stream_id: id, seq, sample_rate_hz: Math.round(rate), pcm_b64: btoa(bin), final }));
}

// ---------------------------------------------------------------- live link ------------
// Another operator's speech: who is speaking, never their words in this page's text box.
function showSpeaking(s) {
  if (s.final) state.speaking.delete(s.stream_id); else state.speaking.set(s.stream_id, s.operator || "someone");
  const names = [...new Set(state.speaking.values())];
  $("others-speaking").textContent = names.map((n) => `${n} is speaking…`).join(" ");
  $("others-speaking").hidden = !names.length;
}

function renderServices(list) {
  state.services = list;
  const plannerUp = list.some((s) => s.service === "planner");
  // a planner that comes back may have restarted: read its state again rather than trust ours
  if (plannerUp && state.plannerUp === false) loadHistory();
  if (plannerUp && !document.querySelector(".exports a[data-format]")) loadExports().catch((e) => showError(e.message));
  state.plannerUp = plannerUp;
  const box = $("services"); box.replaceChildren();
  for (const s of list) {
    if (s.service === "ui") continue;
    const p = document.createElement("span");
    p.className = `pill ${s.state}`; p.textContent = `${s.service}:${s.name}`; p.title = `${s.state}${s.detail ? ` — ${s.detail}` : ""}`;
    box.appendChild(p);
  }
  const sel = $("translator"), current = sel.value;
  const names = list.filter((s) => s.service === "translator").map((s) => s.name);
  if (!names.length) {  // on a vessel this is the shore link: token edits and planning still work here
    const p = document.createElement("span");
    p.className = "pill bad"; p.id = "no-translator";
    p.textContent = "no translator reachable";
    p.title = "Translation is unavailable (on a vessel: the shore link is down). Edit the tokens to plan meanwhile.";
    box.appendChild(p);
  }
  sel.replaceChildren(new Option("any", ""), ...names.map((n) => new Option(n, n)));
  sel.value = names.includes(current) ? current : "";
}

// ---------------------------------------------------------------- sign-in ---------------
// Where the UI has a user file, the session cookie names the author; the name box is then fixed.
let signedIn = null;
function signIn(reason) {
  signedIn = new Promise((resolve) => {
    const dlg = $("signin");
    $("signin-error").textContent = reason && reason !== "sign in first" ? reason : "";
    $("signin-form").onsubmit = async (e) => {
      e.preventDefault();
      try {
        const me = await api("POST", "/api/login", { name: $("signin-name").value.trim(), password: $("signin-password").value });
        $("signin-password").value = "";
        dlg.close(); showMe(me); resolve(me);
      } catch (err) { $("signin-error").textContent = err.message; }
    };
    if (!dlg.open) dlg.showModal();
    $("signin-name").focus();
  });
  return signedIn;
}

function signedInAs() { return state.me && state.me.sign_in ? state.me.name : null; }

function showMe(me) {
  state.me = me;
  $("signout").hidden = !me.sign_in;  // without a user file there is no session to end
  if (!me.sign_in) return;
  state.operator = me.name;
  $("operator").value = me.name; $("operator").disabled = true;
  $("who").hidden = false; $("who").textContent = `${me.name} · ${me.role}`;
  $("signout").hidden = false;
  document.body.dataset.role = me.role;
}

async function whoAmI() {
  try { const me = await api("GET", "/api/me"); showMe(me); return me; }
  catch (e) { if (e.status === 401) return signIn(e.message); throw e; }
}

function connect() {
  const ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/api/ws`);
  state.ws = ws;
  ws.onopen = () => { $("link").textContent = "live"; $("link").className = "pill ok"; };
  ws.onclose = (e) => {
    $("link").textContent = "offline"; $("link").className = "pill bad";
    if (e.code === 4401) { signIn(e.reason).then(connect); return; }  // the session ended: sign in, then resume
    setTimeout(connect, 1000);
  };
  ws.onmessage = (e) => {
    let ev; try { ev = JSON.parse(e.data); } catch (err) { return; }
    if (ev.type === "draft") applyDraft(ev.data);
    else if (ev.type === "services") renderServices(ev.data);
    else if (ev.type === "upload") showUpload(ev.data);
    else if (ev.type === "transcript") { $("speech").textContent = ev.data.text; if (ev.data.final) { $("text").value = ev.data.text; state.heard = ev.data.text.trim(); } }
    else if (ev.type === "speaking") showSpeaking(ev.data);
    else if (w2wVehicle.onEvent(ev)) { /* the vehicle layer's (vehicle.js) */ }
    else if (ev.type === "error") showError(ev.detail);
  };
}

// The current draft and the newest versions, two requests at once; the page draws on their answer.
async function loadHistory() {
  try {
    const [cur, page] = await Promise.all([
      api("GET", "/api/draft").catch((e) => { if (e.status === 404) return null; throw e; }),
      api("GET", "/api/history?limit=50")]);
    const held = state.draft;
    // a newer one came meanwhile (over the live link): also the first draft of an empty store, read as none
    const store = cur ? cur.store_id : page.store_id;
    if (held && held.store_id === store && (!cur || held.version > cur.version)) return;
    state.draft = null; state.history.clear();
    for (const v of page.versions) state.history.set(v.version, v);
    state.more = page.more;
    if (cur) applyDraft(cur); else clearDraft();
  } catch (e) { showError(`no draft loaded: ${e.message}`); }
}

async function loadOlder() {
  const oldest = Math.min(...state.history.keys());
  try {
    const page = await api("GET", `/api/history?before=${oldest}&limit=50`);
    for (const v of page.versions) state.history.set(v.version, v);
    state.more = page.more; renderHistory();
  } catch (e) { showError(`older versions not loaded: ${e.message}`); }
}

// ---------------------------------------------------------------- wiring ---------------
$("operator").value = state.operator;
$("operator").addEventListener("change", () => {
  state.operator = $("operator").value.trim(); localStorage.setItem("w2w.operator", state.operator);
  if (state.operator && $("banner").dataset.ask === "name") { $("banner").hidden = true; delete $("banner").dataset.ask; }
});
$("units").value = units.system;
$("units").addEventListener("change", () => {
  units.set($("units").value);
  if (state.draft) { renderItems(state.draft); renderStats(state.draft.plan); renderProfile(state.draft.plan); }
});
$("item-add").addEventListener("click", insertItem);
$("profile").addEventListener("mousemove", profileHover);
$("profile").addEventListener("mouseleave", hideProfileCursor);
$("text").addEventListener("input", countText);
$("translate").addEventListener("click", translate);
$("text").addEventListener("keydown", (e) => { if (e.key === "Enter" && !e.shiftKey) { e.preventDefault(); translate(); } });
$("tokens").addEventListener("keydown", (e) => { if (e.key === "Enter") { e.preventDefault(); replan(); } });
$("tokens").addEventListener("input", startEdit);
$("tokens").addEventListener("change", replan);
$("conflict-reload").addEventListener("click", reloadTheirs);
$("conflict-reapply").addEventListener("click", reapplyMine);
$("approve").addEventListener("click", approve);
$("upload").addEventListener("click", upload);
$("undo").addEventListener("click", () => step("undo"));
$("redo").addEventListener("click", () => step("redo"));
$("history-more").addEventListener("click", loadOlder);
$("export-unapproved").addEventListener("change", updateButtons);
$("mic").addEventListener("click", toggleMic);
function toggleTheme() { $("theme").setAttribute("aria-pressed", String(document.body.classList.toggle("dark"))); }
$("theme").addEventListener("click", toggleTheme);
$("help").addEventListener("click", () => $("shortcuts").showModal());
document.addEventListener("keydown", (e) => {
  const typing = ["INPUT", "TEXTAREA", "SELECT"].includes(document.activeElement.tagName);
  // in a text field Ctrl+Z is the field's own undo; elsewhere it is the shared draft's
  if (e.key.toLowerCase() === "z" && (e.ctrlKey || e.metaKey) && !typing) { e.preventDefault(); step(e.shiftKey ? "redo" : "undo"); return; }
  if (typing || e.ctrlKey || e.metaKey || e.altKey) return;
  const keys = { "/": () => $("text").focus(), t: () => $("tokens").focus(), a: approve, u: upload, f: fitMission,
                 d: toggleTheme, "?": () => $("shortcuts").showModal() };
  if (keys[e.key]) { e.preventDefault(); keys[e.key](); }
});

$("signout").addEventListener("click", async () => { await api("POST", "/api/logout"); location.reload(); });

(async function start() {
  try { await whoAmI(); } catch (e) { showError(e.message); }
  try { await loadCommands(); } catch (e) { showError(`the command legend did not load: ${e.message}`); }
  try {
    const h = await api("GET", "/api/health");
    $("vessel").textContent = `vessel ${h.vessel}`;
    renderServices(h.services);
    const cfg = await api("GET", "/api/config");
    if (cfg.tiles_url) { L.tileLayer(cfg.tiles_url, { maxZoom: 20, className: "tiles" }).addTo(base); $("map").dataset.tiles = cfg.tiles_url; }
  } catch (e) { showError(e.message); }
  try {
    const ed = await loadEditor();
    $("text").maxLength = ed.text_max_chars; countText();
  } catch (e) { showError(`the item editor is not available: ${e.message}`); }
  drawGraticule();
  loadCoast();
  w2wVehicle.init({ map, api, confirm: confirmAction, author, showInfo, showError, draft: () => state.draft,
                    commandLayer: (i) => state.layers[i] });
  connect();
  loadHistory();
  if (!state.operator && !signedInAs()) {
    $("operator").focus(); showInfo("Give your name (top left) so others see who changed what."); $("banner").dataset.ask = "name";
  }
})();
