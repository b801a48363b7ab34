// Word2Wave vehicle layer: the vehicle on the map (its icon turned to its heading, its trail),
// the mission item and W2W command it flies (highlighted in the token chips and on the map),
// progress and ETA, the link, and a supervisor's Start / Pause / Abort, each confirmed first.
// Everything comes from the bus through the UI's WebSocket ("vehicle", "progress",
// "vehicle_event" events), so a replayed recording shows the same as a live vehicle.
"use strict";

const w2wVehicle = (() => {
  const TRAIL_POINTS = 5000;  // a long mission's trail stays drawable: the oldest points go first
  const v = { ctx: null, icon: null, trail: null, state: null, progress: null, current: null, total: new Map() };
  const el = (id) => document.getElementById(id);

  function fmtEta(s) {
    if (s == null) return "—";
    const h = Math.floor(s / 3600), m = Math.floor((s % 3600) / 60), sec = Math.round(s % 60);
    return h ? `${h} h ${m} min` : m ? `${m} min ${sec} s` : `${sec} s`;
  }
  const fmt = (x, digits, unit) => (x == null ? "—" : `${x.toFixed(digits)}${unit}`);

  function iconHtml(heading) {
    // an arrow pointing north, turned to the heading (unknown: a dot)
    return heading == null ? '<div class="w2w-vehicle-dot"></div>'
      : `<div class="w2w-vehicle" style="transform:rotate(${heading}deg)">▲</div>`;
  }

  function place(lat, lon, heading) {
    const map = v.ctx.map, at = [lat, lon];
    if (!v.icon) {
      v.trail = L.polyline([], { color: "#ff4081", weight: 2, opacity: 0.8, interactive: false }).addTo(map);
      v.icon = L.marker(at, { icon: L.divIcon({ className: "", html: iconHtml(heading), iconSize: [24, 24] }),
                              keyboard: false, zIndexOffset: 1000 }).addTo(map).bindTooltip("vehicle");
    } else {
      v.icon.setLatLng(at);
      v.icon.setIcon(L.divIcon({ className: "", html: iconHtml(heading), iconSize: [24, 24] }));
    }
    const pts = v.trail.getLatLngs();
    const last = pts[pts.length - 1];
    if (!last || last.lat !== lat || last.lng !== lon) {
      pts.push(L.latLng(lat, lon));
      if (pts.length > TRAIL_POINTS) pts.splice(0, pts.length - TRAIL_POINTS);
      v.trail.setLatLngs(pts);
    }
    el("map").dataset.vehicleTrail = String(v.trail.getLatLngs().length);
  }

  function showState(s) {
    v.state = s;
    const link = el("vehicle-link");
    const q = s.link_quality == null ? "" : ` ${Math.round(s.link_quality * 100)} %`;
    link.textContent = { none: "no vehicle", connecting: "connecting…", ok: `link ok${q}`, lost: "link lost" }[s.link];
    link.className = `pill ${s.link === "ok" ? "ok" : s.link === "lost" ? "bad" : ""}`;
    link.title = s.link_detail || s.url;
    el("vehicle-panel").dataset.link = s.link;
    const parts = [];
    if (s.lat != null) parts.push(`${s.lat.toFixed(5)}, ${s.lon.toFixed(5)}`);
    parts.push(`depth ${fmt(s.depth_m, 1, " m")}`, `altitude ${fmt(s.altitude_m, 1, " m")}`,
               `heading ${fmt(s.heading_deg, 0, "°")}`, `${fmt(s.speed_mps, 1, " m/s")}`);
    if (s.mode) parts.push(`${s.mode}${s.armed ? " · armed" : ""}`);
    if (s.battery_pct != null) parts.push(`battery ${s.battery_pct.toFixed(0)} %`);
    el("vehicle-readout").textContent = parts.join(" · ");
    if (s.lat != null && s.lon != null) place(s.lat, s.lon, s.heading_deg);
    updateButtons();
  }

  function markCurrent(index) {
    if (v.current === index) return;
    const old = v.current;
    v.current = index;
    document.querySelectorAll(".chip.current").forEach((c) => c.classList.remove("current"));
    if (index != null) {
      const chip = document.querySelector(`.chip[data-index="${index}"]`);
      if (chip) chip.classList.add("current");
    }
    for (const [i, on] of [[old, false], [index, true]]) {
      const layer = i == null ? null : v.ctx.commandLayer(i);
      const path = layer && layer.poly && layer.poly.getElement && layer.poly.getElement();
      if (path) path.classList.toggle("w2w-current", on);
    }
    el("vehicle-panel").dataset.command = index == null ? "" : String(index);
  }

  function showProgress(p) {
    v.progress = p;
    if (p.version != null && p.distance_to_go_m != null) {
      v.total.set(p.version, Math.max(v.total.get(p.version) || 0, p.distance_to_go_m));
    }
    const total = p.version != null ? v.total.get(p.version) : null;
    const bar = el("vehicle-progress");
    bar.value = total ? Math.min(1, Math.max(0, 1 - p.distance_to_go_m / total)) : p.state === "done" ? 1 : 0;
    const panel = el("vehicle-panel");
    panel.dataset.state = p.state; panel.dataset.item = p.mission_item == null ? "" : String(p.mission_item);
    el("vehicle-mission").textContent = p.state === "none" ? "no mission loaded through the vehicle service"
      : `v${p.version}: ${p.state}` + (p.mission_item != null ? ` · item ${p.mission_item}/${p.item_count - 1}` : "")
        + (p.command != null ? ` · command ${p.command + 1} ${p.command_text || ""}` : "")
        + ` · ${fmt(p.distance_to_go_m, 0, " m")} to go · ETA ${fmtEta(p.eta_s)}`;
    const draft = v.ctx.draft();
    // the highlight belongs to the mission on the vehicle: only while the page shows that version
    markCurrent(draft && draft.version === p.version && p.state !== "done" ? p.command : null);
    updateButtons();
  }

  function updateButtons() {
    const s = v.state, p = v.progress, up = s && s.link === "ok", loaded = p && p.version != null;
    const flying = s && s.armed && s.mode === "AUTO";
    el("vehicle-start").disabled = !(up && loaded && ["loaded", "paused", "aborted"].includes(p.state));
    // holding and aborting stay open for a mission the service did not load (it restarted meanwhile)
    el("vehicle-pause").disabled = !(up && (loaded ? p.state === "running" : flying));
    el("vehicle-abort").disabled = !(up && (loaded ? p.state !== "done" : s.armed));
  }

  // the version a command confirms: the mission on the vehicle, else the one the page shows
  function versionFor() {
    const p = v.progress, d = v.ctx.draft();
    return p && p.version != null ? p.version : d ? d.version : null;
  }

  const WHAT = { start: "arm the vehicle and start (or resume) the mission in AUTO",
                 pause: "hold the vehicle's position (POSHOLD)",
                 abort: "abort the mission (the vehicle profile says whether it surfaces or holds)" };

  async function command(action) {
    const version = versionFor(), known = v.progress && v.progress.version != null;
    if (version == null || el(`vehicle-${action}`).disabled) return;
    const what = known ? `version ${version} on the vehicle` : "the vehicle's mission (not loaded through this service)";
    const ok = await v.ctx.confirm(`${action[0].toUpperCase()}${action.slice(1)} ${what}: ${WHAT[action]}, `
                                   + `as ${v.ctx.author()}?`);
    if (!ok) return;
    try {
      const r = await v.ctx.api("POST", `/api/vehicle/${action}`, { version, author: v.ctx.author() });
      v.ctx.showInfo(r.message);
    } catch (e) { v.ctx.showError(e.data && e.data.message ? e.data.message : `${action} failed: ${e.message}`); }
  }

  function showEvent(e) {
    el("vehicle-event").textContent = `${e.author}: ${e.message}`;
    el("vehicle-event").className = e.accepted ? "muted" : "field-error";
  }

  return {
    // ctx: { map, api, confirm, author, showInfo, showError, draft(), commandLayer(i) }
    async init(ctx) {
      v.ctx = ctx;
      for (const action of ["start", "pause", "abort"]) el(`vehicle-${action}`).addEventListener("click", () => command(action));
      try {
        const now = await ctx.api("GET", "/api/vehicle");
        if (now.state) showState(now.state);
        if (now.progress) showProgress(now.progress);
        if (now.last_command) showEvent(now.last_command);
        if (!now.service_running && !now.state) el("vehicle-readout").textContent = "no vehicle service is running";
      } catch (e) { el("vehicle-readout").textContent = `vehicle: ${e.message}`; }
    },
    // a WebSocket event; true when it was the vehicle's
    onEvent(ev) {
      if (ev.type === "vehicle") showState(ev.data);
      else if (ev.type === "progress") showProgress(ev.data);
      else if (ev.type === "vehicle_event") showEvent(ev.data);
      else if (ev.type === "position") { if (!v.state) place(ev.data.latitude, ev.data.longitude, null); }  // an older recording
      else return false;
      return true;
    },
    // the draft was redrawn: its chips and layers are new, so mark the command again
    redrawn() { const p = v.progress; v.current = undefined; if (p) showProgress(p); },
  };
})();
