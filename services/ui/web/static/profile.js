// The depth/altitude profile: distance along the path across, depth downwards from the surface;
// where the vehicle holds an altitude above the seabed (the seabed's depth is not known) those
// legs get their own band, seabed at the bottom. The vehicle's limits are drawn in each band,
// and the pointer over the profile shows the place on the map.
"use strict";

const SVGNS = "http://www.w3.org/2000/svg";
const PROFILE = { w: 400, pad: { l: 46, r: 8, t: 8, b: 30 }, band: 70, gap: 22 };
const profileState = { pts: [], x: null, cursor: null, total: 0 };

function niceStep(span, n) {
  const raw = span / Math.max(1, n), mag = 10 ** Math.floor(Math.log10(raw));
  return [1, 2, 2.5, 5, 10].map((f) => f * mag).find((s) => s >= raw) || 10 * mag;
}
function svgEl(tag, attrs, text) {
  const el = document.createElementNS(SVGNS, tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  if (text !== undefined) el.textContent = text;
  return el;
}

function renderProfile(plan) {
  const svg = $("profile"); svg.replaceChildren();
  profileState.pts = [];
  hideProfileCursor();
  if (!plan || plan.waypoints.length < 2) { svg.setAttribute("viewBox", "0 0 400 40"); svg.setAttribute("aria-label", "depth and altitude profile: no mission"); return; }
  const w = plan.waypoints;
  // distance along the path: each command's legs add up to its geodesic length from the planner,
  // shared out between its waypoints in proportion to the (spherical) length of each piece
  const piece = w.map((p, i) => (i ? metres([w[i - 1].lat, w[i - 1].lon], [p.lat, p.lon]) : 0));
  const sphere = new Map(), geodesic = new Map(((plan.legs) || []).map((leg) => [leg.command, leg.length_m]));
  w.forEach((p, i) => sphere.set(p.command, (sphere.get(p.command) || 0) + piece[i]));
  let d = 0;
  w.forEach((p, i) => {
    const s = sphere.get(p.command), g = geodesic.get(p.command);
    d += s > 0 && g !== undefined ? piece[i] * (g / s) : piece[i];
    profileState.pts.push({ d, depth: p.depth_m, alt: p.altitude_m, command: p.command, i });
  });
  profileState.total = d;
  const env = plan.vehicle;
  const depths = w.map((p) => p.depth_m).filter((v) => v !== null && v !== undefined);
  const alts = w.map((p) => p.altitude_m).filter((v) => v !== null && v !== undefined);
  const bands = [];
  if (depths.length) bands.push({ kind: "depth", max: Math.max(...depths), limit: env ? env.max_depth_m : null });
  if (alts.length) bands.push({ kind: "altitude", max: Math.max(...alts, env ? env.min_altitude_m : 0), limit: env ? env.min_altitude_m : null });
  const { l, r, t, b } = PROFILE.pad, innerW = PROFILE.w - l - r;
  const height = t + bands.length * PROFILE.band + (bands.length - 1) * PROFILE.gap + b;
  svg.setAttribute("viewBox", `0 0 ${PROFILE.w} ${height}`);
  // distance axis in the operator's units: m/ft for a short mission, km/nmi for a long one
  const long = d >= units.u.longFrom, xUnit = long ? units.u.long : units.u.len;
  const xScale = long ? 1 / units.u.longM : units.toShown("m", 1);
  const X = (m) => l + (m / Math.max(d, 1e-9)) * innerW;
  profileState.x = X;
  const summary = [];
  bands.forEach((band, n) => {
    const top = t + n * (PROFILE.band + PROFILE.gap), bottom = top + PROFILE.band;
    const shownMax = Math.max(units.toShown("m", band.max), 1) * 1.15;
    const step = niceStep(shownMax, 3), axisMax = Math.ceil(shownMax / step) * step;
    // depth: 0 at the top, deeper downwards; altitude: the seabed at the bottom, higher upwards
    const Y = band.kind === "depth" ? (m) => top + (units.toShown("m", m) / axisMax) * PROFILE.band
      : (m) => bottom - (units.toShown("m", m) / axisMax) * PROFILE.band;
    const g = svgEl("g", { class: `band band-${band.kind}` });
    g.append(svgEl("rect", { x: l, y: top, width: innerW, height: PROFILE.band, class: "plot" }));
    for (let v = 0; v <= axisMax + 1e-9; v += step) {
      const y = band.kind === "depth" ? top + (v / axisMax) * PROFILE.band : bottom - (v / axisMax) * PROFILE.band;
      g.append(svgEl("line", { x1: l - 3, x2: l + innerW, y1: y, y2: y, class: "tick" }));
      g.append(svgEl("text", { x: l - 5, y: y + 3, class: "axis axis-y", "text-anchor": "end" }, units.round(v)));
    }
    const title = band.kind === "depth" ? `depth (${units.u.len}) ↓` : `altitude above seabed (${units.u.len})`;
    g.append(svgEl("text", { x: l + 2, y: top - 1, class: "axis axis-title", "data-band": band.kind }, title));
    if (band.kind === "altitude") g.append(svgEl("line", { x1: l, x2: l + innerW, y1: bottom, y2: bottom, class: "seabed" }));
    // the vehicle's limit: deepest depth, lowest altitude (off scale: said in words)
    if (band.limit !== null) {
      const lim = units.toShown("m", band.limit);
      const label = band.kind === "depth" ? `max depth ${units.length(band.limit)}` : `min altitude ${units.length(band.limit)}`;
      if (lim <= axisMax) {
        const y = Y(band.limit);
        g.append(svgEl("line", { x1: l, x2: l + innerW, y1: y, y2: y, class: "limit", "data-limit": band.kind }));
        g.append(svgEl("text", { x: l + innerW - 2, y: band.kind === "depth" ? y - 2 : y - 2, class: "axis limit-label", "text-anchor": "end" }, label));
      } else {
        g.append(svgEl("text", { x: l + innerW - 2, y: bottom - 3, class: "axis limit-label", "text-anchor": "end", "data-limit": band.kind }, `${label} (below the scale)`));
      }
    }
    let path = "", on = false;
    const segs = [];
    for (const p of profileState.pts) {
      const v = band.kind === "depth" ? p.depth : p.alt;
      if (v === null || v === undefined) { on = false; continue; }
      path += `${on ? "L" : "M"}${X(p.d).toFixed(1)},${Y(v).toFixed(1)} `; on = true;
      segs.push(p);
    }
    g.append(svgEl("path", { d: path, class: `series series-${band.kind}` }));
    // per-command pieces over the line, for the map's hover to light up
    const byCmd = new Map();
    for (const p of segs) { if (!byCmd.has(p.command)) byCmd.set(p.command, []); byCmd.get(p.command).push(p); }
    for (const [cmd, ps] of byCmd) {
      const k = profileState.pts.findIndex((q) => q === ps[0]);
      const lead = k > 0 ? profileState.pts[k - 1] : null;
      const leadV = lead ? (band.kind === "depth" ? lead.depth : lead.alt) : null;
      const all = leadV !== null && leadV !== undefined ? [lead, ...ps] : ps;
      const dd = all.map((p, j) => `${j ? "L" : "M"}${X(p.d).toFixed(1)},${Y(band.kind === "depth" ? p.depth : p.alt).toFixed(1)}`).join(" ");
      g.append(svgEl("path", { d: dd, class: "cmd-seg", "data-command": cmd }));
    }
    svg.append(g);
    summary.push(`${band.kind === "depth" ? "depth" : "altitude above seabed"} ${units.length(Math.min(...(band.kind === "depth" ? depths : alts)))} to ${units.length(band.max)}`);
  });
  // distance axis under the last band
  const axisY = height - b + 4, xMax = d * xScale, xs = niceStep(xMax, 5);
  for (let v = 0; v <= xMax + 1e-9; v += xs) {
    const x = l + (v / Math.max(xMax, 1e-9)) * innerW;
    svg.append(svgEl("line", { x1: x, x2: x, y1: axisY - 4, y2: axisY, class: "tick" }));
    svg.append(svgEl("text", { x, y: axisY + 9, class: "axis axis-x", "text-anchor": "middle" }, units.round(v)));
  }
  svg.append(svgEl("text", { x: l + innerW, y: height - 2, class: "axis axis-title", "text-anchor": "end" }, `distance along the path (${xUnit})`));
  profileState.cursor = svgEl("line", { x1: 0, x2: 0, y1: t, y2: height - b, class: "cursor", visibility: "hidden" });
  svg.append(profileState.cursor);
  svg.setAttribute("aria-label", `profile over ${units.distance(d)}: ${summary.join("; ")}`);
}

function profileHighlight(i, on) {
  document.querySelectorAll(`#profile .cmd-seg[data-command="${i}"]`).forEach((el) => el.classList.toggle("hl", on));
}

let profileMarker = null;
function hideProfileCursor() {
  if (profileMarker) { map.removeLayer(profileMarker); profileMarker = null; }
  if (profileState.cursor) profileState.cursor.setAttribute("visibility", "hidden");
  $("profile-readout").textContent = "";
}

// The pointer at some distance along the path: the nearest waypoint, on the map and in words.
function profileHover(evt) {
  const svg = $("profile"), pts = profileState.pts;
  if (!pts.length || !profileState.x) return;
  const box = svg.getBoundingClientRect(), vb = svg.viewBox.baseVal;
  const sx = ((evt.clientX - box.left) / box.width) * vb.width;
  const { l, r } = PROFILE.pad, along = ((sx - l) / (PROFILE.w - l - r)) * profileState.total;
  let best = pts[0];
  for (const p of pts) if (Math.abs(p.d - along) < Math.abs(best.d - along)) best = p;
  const x = profileState.x(best.d);
  profileState.cursor.setAttribute("x1", x); profileState.cursor.setAttribute("x2", x); profileState.cursor.setAttribute("visibility", "visible");
  const wp = state.draft.plan.waypoints[best.i];
  if (!profileMarker) profileMarker = L.circleMarker([wp.lat, wp.lon], { radius: 7, className: "profile-marker", interactive: false }).addTo(map);
  else profileMarker.setLatLng([wp.lat, wp.lon]);
  const z = best.depth !== null && best.depth !== undefined ? `depth ${units.length(best.depth)}` : `altitude ${units.length(best.alt)} above seabed`;
  $("profile-readout").textContent = `waypoint ${best.i + 1} (command ${best.command + 1}): ${units.distance(best.d)} along, ${z}`;
}
