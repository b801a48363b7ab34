// Units for display: the operator reads metric or nautical figures; the tokens stay canonical
// (metres, metres per second, degrees), and what the operator types in a field is converted back.
"use strict";

const FT_PER_M = 1 / 0.3048, KN_PER_MPS = 3600 / 1852, NMI_M = 1852;
const UNIT_SYSTEMS = {
  // a path from `longFrom` metres up is given in the long unit: 1 km; a tenth of a nautical mile
  metric: { len: "m", speed: "m/s", long: "km", longM: 1000, longFrom: 1000 },
  nautical: { len: "ft", speed: "kn", long: "nmi", longM: NMI_M, longFrom: NMI_M / 10 },
};

const units = {
  system: UNIT_SYSTEMS[localStorage.getItem("w2w.units")] ? localStorage.getItem("w2w.units") : "metric",
  get u() { return UNIT_SYSTEMS[this.system]; },
  set(system) { if (UNIT_SYSTEMS[system]) { this.system = system; localStorage.setItem("w2w.units", system); } },

  // a canonical unit ("m", "m/s", "°", "") -> the unit shown for it
  shown(unit) { return unit === "m" ? this.u.len : unit === "m/s" ? this.u.speed : unit; },
  // a canonical value -> the shown unit's value, and back (6 decimals, as the language keeps converted values)
  toShown(unit, v) { return unit === "m" && this.system === "nautical" ? v * FT_PER_M : unit === "m/s" && this.system === "nautical" ? v * KN_PER_MPS : v; },
  fromShown(unit, v) {
    const c = unit === "m" && this.system === "nautical" ? v / FT_PER_M : unit === "m/s" && this.system === "nautical" ? v / KN_PER_MPS : v;
    return Math.round(c * 1e6) / 1e6;
  },

  // sensible rounding: three significant figures for small values, whole units above 100
  round(v) {
    const a = Math.abs(v);
    const d = a === 0 || a >= 100 ? 0 : a >= 10 ? 1 : a >= 1 ? 2 : 3;
    return Number(v.toFixed(d)).toString();
  },
  length(m) { return `${this.round(this.toShown("m", m))} ${this.u.len}`; },
  // a path's length: km or nmi (from longFrom up), else metres or feet
  distance(m) { return m >= this.u.longFrom ? `${(m / this.u.longM).toFixed(2)} ${this.u.long}` : this.length(m); },
  speed(mps) { return `${Number(this.toShown("m/s", mps).toFixed(1))} ${this.u.speed}`; },
  angle(deg) { return `${Number(deg.toFixed(1))}°`; },
};

function fmtDuration(s) {
  if (s < 60) return `${Math.round(s)} s`;
  const h = Math.floor(s / 3600), m = Math.round((s % 3600) / 60);
  return h ? `${h} h ${m} min` : `${m} min`;
}
// elapsed time from the start, as a clock: T+0:12:05
function fmtEta(s) {
  const t = Math.round(s), h = Math.floor(t / 3600), m = Math.floor((t % 3600) / 60), sec = t % 60;
  return `T+${h}:${String(m).padStart(2, "0")}:${String(sec).padStart(2, "0")}`;
}
