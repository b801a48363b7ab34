// The mission item list: one row per command with typed fields in the operator's units, the
// planner's checks on each row, insert/delete/reorder. The token line is the one truth: a row
// edit rewrites its command's arguments there and re-plans, exactly as typing in the line does.
"use strict";

const items = { layout: null, selected: null, commands: [] };

// "[Mv: 180, 30, 1, n, n]" -> { kind: "Mv", args: ["180", "30", "1", "n", "n"] } (an alias: its symbol)
function commandArgs(text) {
  const m = text.match(/^\[\s*([A-Za-z]+)\s*:(.*)\]$/s);
  if (!m) return { kind: "?", args: [] };
  return { kind: ALIASES[m[1]] || m[1], args: m[2].split(",").map((a) => a.trim()) };
}
function commandText(c) { return `[${c.kind}: ${c.args.join(", ")}]`; }
function tokensOf(commands) { return commands.map(commandText).join(" "); }

// a typed value as a token number: plain decimal, six decimals at most (the planner canonicalises it)
function tokenNumber(v) { return String(Math.round(v * 1e6) / 1e6); }

function layoutOf(kind) { return items.layout && items.layout.get(kind); }

async function loadEditor() {
  const e = await api("GET", "/api/editor");
  items.layout = new Map(e.commands.map((c) => [c.symbol, c]));
  const sel = $("item-kind");
  sel.replaceChildren(...e.commands.map((c) => new Option(`${c.symbol} — ${kindOf(c.symbol).name}`, c.symbol)));
  sel.value = (e.commands.find((c) => c.leg) || e.commands[0]).symbol;
  return e;
}

function renderItems(draft) {
  const ol = $("items");
  const focused = document.activeElement && document.activeElement.closest && document.activeElement.closest("#items [data-field]");
  const keep = focused ? { index: focused.closest("li").dataset.index, field: focused.dataset.field } : null;
  ol.replaceChildren();
  items.commands = draft ? parseTokens(draft.tokens).map((c) => commandArgs(c.text)) : [];
  if (!items.layout) return;
  const plan = draft && draft.plan;
  const legs = new Map(((plan && plan.legs) || []).map((l) => [l.command, l]));
  items.commands.forEach((c, i) => ol.appendChild(itemRow(c, i, plan, legs.get(i))));
  if (items.selected !== null && items.selected < items.commands.length) markSelected(items.selected, false);
  if (keep) {
    const again = ol.querySelector(`li[data-index="${keep.index}"] [data-field="${keep.field}"]`);
    if (again) again.focus();
  }
}

function itemRow(c, i, plan, leg) {
  const lay = layoutOf(c.kind), k = kindOf(c.kind);
  const li = document.createElement("li");
  li.className = "item"; li.dataset.index = String(i); li.style.setProperty("--c", k.color);
  const head = document.createElement("div"); head.className = "item-head";
  const title = document.createElement("span"); title.className = "item-title";
  title.textContent = `${i + 1} ${k.name}`;
  title.setAttribute("aria-label", `${i + 1} ${k.name}: show command ${i + 1} on the map`);  // starts with what it shows
  pressable(title, () => { selectItem(i); focusCommand(i); });
  head.append(title);
  const info = document.createElement("span"); info.className = "item-leg muted"; info.dataset.leg = String(i);
  if (leg) info.textContent = `${units.distance(leg.length_m)} · ${units.speed(leg.speed_mps)} · ${fmtEta(leg.eta_s)}`;
  info.title = "path length, speed and time from the start when this command is done";
  head.append(info);
  const tools = document.createElement("span"); tools.className = "item-tools";
  const tool = (label, text, fn, disabled) => {
    const b = document.createElement("button"); b.type = "button"; b.textContent = text; b.setAttribute("aria-label", label); b.title = label;
    b.disabled = !!disabled; b.addEventListener("click", fn); tools.append(b);
  };
  tool(`move command ${i + 1} up`, "↑", () => moveItem(i, -1), i === 0);
  tool(`move command ${i + 1} down`, "↓", () => moveItem(i, 1), i === items.commands.length - 1);
  tool(`delete command ${i + 1}`, "✕", () => deleteItem(i));
  head.append(tools);
  li.append(head);
  li.addEventListener("mouseenter", () => highlight(i, true));
  li.addEventListener("mouseleave", () => highlight(i, false));

  const fields = document.createElement("div"); fields.className = "item-fields";
  const zMode = lay ? c.args[lay.fields.findIndex((f) => f.kind.startsWith("zmode"))] : undefined;
  (lay ? lay.fields : []).forEach((f, n) => {
    const label = document.createElement("label"); label.className = "item-field";
    const id = `item-${i}-${f.name}`;
    const name = document.createElement("span");
    const unit = units.shown(f.unit);
    name.textContent = unit ? `${f.label} (${unit})` : f.label;
    let input;
    if (f.choices.length) {
      input = document.createElement("select");
      for (const ch of f.choices) input.append(new Option(ch === "d" ? "depth" : ch === "a" ? "altitude" : ch === "n" ? "keep" : ch, ch));
      input.value = c.args[n];
    } else {
      input = document.createElement("input");
      input.inputMode = "decimal"; input.autocomplete = "off"; input.size = 7;
      const raw = c.args[n];
      const v = Number(raw);
      // a converted value is rounded for reading; a canonical one (metres, degrees) is shown as it is
      const converted = units.toShown(f.unit, v) !== v;
      input.value = raw === "n" || raw === undefined ? "" : Number.isFinite(v) && converted ? units.round(units.toShown(f.unit, v)) : raw;
      if (f.kind === "z" && zMode === "n") { input.disabled = true; input.placeholder = "n"; input.title = "z-mode keep: no value"; }
    }
    input.id = id; input.dataset.field = f.name;
    input.addEventListener("change", () => editField(i, n, f, input));
    input.addEventListener("keydown", (e) => { if (e.key === "Enter") { e.preventDefault(); input.blur(); } });
    label.append(name, input);
    fields.append(label);
  });
  li.append(fields);

  const err = document.createElement("div"); err.className = "item-errors"; err.id = `item-${i}-errors`;
  const checks = ((plan && plan.checks) || []).filter((x) => x.command === i);
  for (const x of checks) {
    const p = document.createElement("p"); p.className = `item-check ${x.level}`; p.dataset.code = x.code;
    p.innerHTML = `<span class="lvl ${x.level}" aria-hidden="true"></span><span></span>`;
    p.lastChild.textContent = `${x.level}: ${x.message}`;
    err.append(p);
  }
  li.append(err);
  if (checks.length) {
    li.classList.add(checks.some((x) => x.level === "error") ? "has-error" : "has-warning");
    fields.querySelectorAll("input, select").forEach((el) => el.setAttribute("aria-describedby", err.id));
    if (checks.some((x) => x.level === "error")) fields.querySelectorAll("input, select").forEach((el) => el.setAttribute("aria-invalid", "true"));
  }
  return li;
}

function fieldError(i, text) {
  const err = document.querySelector(`#items li[data-index="${i}"] .item-errors`);
  if (!err) return;
  const p = document.createElement("p"); p.className = "item-check error local"; p.setAttribute("role", "alert");
  p.innerHTML = `<span class="lvl error" aria-hidden="true"></span><span></span>`;
  p.lastChild.textContent = text; err.prepend(p);
}

// One field changed: check its type here (a number, in the shown unit), then re-plan the
// tokens with only that argument rewritten; the planner's checks come back on the row.
function editField(i, n, f, input) {
  const c = items.commands[i];
  const args = [...c.args];
  if (f.choices.length) {
    args[n] = input.value;
    if (f.kind.startsWith("zmode")) {
      const z = layoutOf(c.kind).fields.findIndex((x) => x.kind === "z");
      if (z >= 0 && input.value === "n") args[z] = "n";
      else if (z >= 0 && args[z] === "n") args[z] = "0";
    }
  } else {
    const text = input.value.trim().replace(",", ".");
    const v = Number(text);
    if (text === "" || !Number.isFinite(v)) {
      input.setAttribute("aria-invalid", "true");
      fieldError(i, `${f.label}: “${input.value}” is not a number${units.shown(f.unit) ? ` (in ${units.shown(f.unit)})` : ""}`);
      return;
    }
    args[n] = tokenNumber(units.fromShown(f.unit, v));
  }
  const commands = items.commands.map((x, j) => (j === i ? { kind: x.kind, args } : x));
  planItems(commands);
}

function planItems(commands) {
  startEdit();
  state.keepView = true;
  $("tokens").value = tokensOf(commands);
  replan();
}

function moveItem(i, by) {
  const j = i + by, cmds = [...items.commands];
  if (j < 0 || j >= cmds.length) return;
  [cmds[i], cmds[j]] = [cmds[j], cmds[i]];
  items.selected = j;
  planItems(cmds);
}

function deleteItem(i) {
  const cmds = items.commands.filter((_, j) => j !== i);
  if (!cmds.length) { showError("a mission needs at least one command: edit the row instead"); return; }
  items.selected = null;
  planItems(cmds);
}

// Insert a command of the chosen kind; a start or an end is put where the mission stands there.
function insertItem() {
  const kind = $("item-kind").value, lay = layoutOf(kind);
  if (!lay) return;
  const cmds = [...items.commands];
  const isEnd = (c) => { const l = layoutOf(c.kind); return !!(l && l.ends); };
  const endAt = cmds.findIndex(isEnd), last = endAt >= 0 ? endAt : cmds.length;
  // a start goes first and an end last; anything else after the selected row, and before the end
  const at = lay.starts ? 0 : lay.ends ? cmds.length : Math.min(items.selected !== null ? items.selected + 1 : last, last);
  const c = commandArgs(lay.template);
  if (lay.position && state.draft && state.draft.plan) {
    const pos = [...state.draft.plan.positions].reverse().find((p) => p.command < at) || state.draft.plan.positions[0];
    if (pos) c.args = [tokenNumber(pos.lat), tokenNumber(pos.lon)];
  }
  cmds.splice(at, 0, c);
  items.selected = at;
  planItems(cmds);
}

function markSelected(i, scroll) {
  document.querySelectorAll("#items li.selected").forEach((li) => { li.classList.remove("selected"); li.removeAttribute("aria-current"); });
  const li = document.querySelector(`#items li[data-index="${i}"]`);
  if (!li) return;
  li.classList.add("selected"); li.setAttribute("aria-current", "true");
  if (scroll) li.scrollIntoView({ block: "nearest" });
}

function selectItem(i) { items.selected = i; markSelected(i, true); }

// The drag of a move's end point: its bearing and distance from where the move starts, on the
// ellipsoid (the UI service answers with the planner's geodesic).
async function dragMove(i, from, to) {
  const c = items.commands[i], lay = c && layoutOf(c.kind);
  if (!lay || !lay.leg) return;
  try {
    const g = await api("GET", `/api/geodesic?from_lat=${from[0]}&from_lon=${from[1]}&to_lat=${to.lat}&to_lon=${to.lng}`);
    const args = [...c.args];
    args[lay.fields.findIndex((f) => f.name === "bearing_deg")] = tokenNumber(Math.round(g.bearing_deg * 10) / 10 % 360);
    args[lay.fields.findIndex((f) => f.name === "distance_m")] = tokenNumber(Math.max(0.1, Math.round(g.distance_m * 10) / 10));
    selectItem(i);
    planItems(items.commands.map((x, j) => (j === i ? { kind: c.kind, args } : x)));
  } catch (e) { showError(`the move was not changed: ${e.message}`); if (state.draft) drawMission(state.draft); }
}
