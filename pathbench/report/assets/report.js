// The pathbench results browser (pathbench/report/html.py): tables that sort and filter, the
// figures, and a trial view that draws a trial's path on its map. No network: the data is the
// JSON in #pathbench-data.
"use strict";

const DATA = JSON.parse(document.getElementById("pathbench-data").textContent);
const ALL = "(all)";

function el(tag, attrs, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs || {})) {
    if (key === "text") node.textContent = value;
    else node.setAttribute(key, value);
  }
  for (const child of children) if (child) node.append(child);
  return node;
}

// A table that sorts on a click on its header and filters on its env, planner, map and
// status columns (and on any text); onRow(i) is called with the data row clicked.
function dataTable(spec, onRow) {
  const state = { column: -1, descending: false, filters: {}, text: "" };
  const section = el("section", { id: "section-" + spec.name });
  section.append(el("h2", { text: spec.title }));
  const bar = el("div", { class: "bar" });
  for (const column of spec.filters) {
    const c = spec.columns.indexOf(column);
    const values = [...new Set(spec.rows.map((r) => r[c]))].sort();
    const select = el("select", { id: `filter-${spec.name}-${column}` });
    for (const v of [ALL, ...values]) select.append(el("option", { value: v, text: v }));
    select.addEventListener("change", () => {
      state.filters[c] = select.value;
      render();
    });
    bar.append(el("label", { text: column + " " }, select));
  }
  const search = el("input", { type: "search", id: `search-${spec.name}`, placeholder: "any text" });
  search.addEventListener("input", () => {
    state.text = search.value.toLowerCase();
    render();
  });
  bar.append(search);
  const count = el("span", { class: "count", id: `count-${spec.name}` });
  bar.append(count);
  section.append(bar);
  const table = el("table", { id: "table-" + spec.name });
  const head = el("tr");
  const numeric = spec.columns.map((_, c) => spec.keys.some((k) => k[c] !== null));
  spec.columns.forEach((name, c) => {
    const th = el("th", { text: name, "data-column": String(c) });
    th.addEventListener("click", () => {
      state.descending = state.column === c ? !state.descending : false;
      state.column = c;
      render();
    });
    head.append(th);
  });
  const body = el("tbody");
  table.append(el("thead", {}, head), body);
  section.append(el("div", { class: "scroll" }, table));
  if (spec.note) section.append(el("p", { class: "note", text: spec.note }));

  function visible() {
    let rows = spec.rows.map((_, i) => i).filter((i) => {
      const row = spec.rows[i];
      for (const [c, v] of Object.entries(state.filters)) if (v !== ALL && row[c] !== v) return false;
      return !state.text || row.some((cell) => cell.toLowerCase().includes(state.text));
    });
    const c = state.column;
    if (c >= 0) {
      const sign = state.descending ? -1 : 1;
      rows = rows.slice().sort((a, b) => {
        const ka = spec.keys[a][c], kb = spec.keys[b][c];
        if (ka !== null && kb !== null) return sign * (ka - kb) || a - b;
        if (ka !== null || kb !== null) return ka === null ? 1 : -1; // text and blanks last
        return sign * spec.rows[a][c].localeCompare(spec.rows[b][c]) || a - b;
      });
    }
    return rows;
  }

  function render() {
    const rows = visible();
    body.replaceChildren(...rows.map((i) => {
      const tr = el("tr", { "data-row": String(i) });
      spec.rows[i].forEach((cell, c) => tr.append(el("td", numeric[c] ? { class: "num", text: cell } : { text: cell })));
      if (onRow) tr.addEventListener("click", () => onRow(i, tr));
      return tr;
    }));
    count.textContent = `${rows.length} of ${spec.rows.length} rows`;
    head.querySelectorAll("th").forEach((th, c) => {
      th.className = c === state.column ? (state.descending ? "desc" : "asc") : "";
    });
  }
  render();
  return section;
}

// The occupancy grid of manifest.encode_map: base64 of numpy.packbits (most significant bit
// first) of the row-major grid, True = blocked.
function decodeMap(entry) {
  const bytes = atob(entry.blocked);
  const blocked = new Uint8Array(entry.width * entry.height);
  for (let i = 0; i < blocked.length; i++) blocked[i] = (bytes.charCodeAt(i >> 3) >> (7 - (i & 7))) & 1;
  return { width: entry.width, height: entry.height, blocked };
}

const decoded = {};

// The trial view: the map in pathbench's frame (cell (c, r) covers [c, c+1] x [r, r+1], y
// down), the trial's path in world coordinates, start (green disc) and goal (red disc).
function drawTrial(canvas, info, i) {
  const spec = DATA.trials;
  const row = spec.rows[i];
  const cell = (name) => row[spec.columns.indexOf(name)];
  const key = DATA.scene[i];
  const scene = key === null ? null : DATA.scenes[key];
  const path = DATA.paths[i];
  const facts = el("dl");
  spec.columns.forEach((name, c) => facts.append(el("dt", { text: name }), el("dd", { text: row[c] })));
  facts.append(el("dt", { text: "path" }), el("dd", { text: path ? `${path[0].length} points` : "not saved" }));
  info.replaceChildren(el("h3", { text: `${cell("planner")} on ${cell("env")}` }), facts);
  const ctx = canvas.getContext("2d");
  if (!scene) {
    canvas.width = canvas.height = 0;
    info.append(el("p", { text: "The manifest holds no map for this trial." }));
    return;
  }
  const map = decoded[scene.map] || (decoded[scene.map] = decodeMap(DATA.maps[scene.map]));
  const scale = Math.max(1, Math.floor(440 / Math.max(map.width, map.height)));
  canvas.width = map.width * scale;
  canvas.height = map.height * scale;
  canvas.dataset.scale = String(scale);
  canvas.dataset.trial = String(i);
  const image = ctx.createImageData(map.width, map.height);
  for (let p = 0; p < map.blocked.length; p++) {
    const v = map.blocked[p] ? 58 : 255;
    image.data.set([v, v, v, 255], 4 * p);
  }
  const grid = document.createElement("canvas");
  grid.width = map.width;
  grid.height = map.height;
  grid.getContext("2d").putImageData(image, 0, 0);
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(grid, 0, 0, canvas.width, canvas.height);
  if (scale >= 6) { // cell borders, as the report's figures draw them on small maps
    ctx.strokeStyle = "#c8c8c8";
    ctx.lineWidth = 0.5;
    ctx.beginPath();
    for (let x = 1; x < map.width; x++) { ctx.moveTo(x * scale, 0); ctx.lineTo(x * scale, canvas.height); }
    for (let y = 1; y < map.height; y++) { ctx.moveTo(0, y * scale); ctx.lineTo(canvas.width, y * scale); }
    ctx.stroke();
  }
  if (path) {
    ctx.strokeStyle = DATA.colours[cell("planner")] || "#d62728";
    ctx.lineWidth = Math.max(2, scale / 4);
    ctx.lineJoin = "round";
    ctx.beginPath();
    path[0].forEach((x, k) => (k ? ctx.lineTo : ctx.moveTo).call(ctx, x * scale, path[1][k] * scale));
    ctx.stroke();
  }
  drawObstacles(ctx, scale, DATA.obstacles[i], info);
  for (const [point, colour] of [[scene.start, "#2ca02c"], [scene.goal, "#e31a1c"]]) {
    ctx.fillStyle = colour;
    ctx.beginPath();
    ctx.arc(point[0] * scale, point[1] * scale, Math.max(3, scale / 3), 0, 2 * Math.PI);
    ctx.fill();
  }
}

// A dynamic trial's moving obstacles: each track over the robot's travel (dashed), and the
// disc at its closest approach to the robot where that came within NEAR cells.
const NEAR = 2.0;
function drawObstacles(ctx, scale, obstacles, info) {
  if (!obstacles) return;
  ctx.save();
  ctx.strokeStyle = "#1f78b4";
  ctx.lineWidth = 1.5;
  ctx.setLineDash([6, 4]);
  for (const o of obstacles) {
    ctx.beginPath();
    let drawing = false;
    o.track[0].forEach((x, k) => {
      const y = o.track[1][k];
      if (x === null || y === null) { drawing = false; return; }
      (drawing ? ctx.lineTo : ctx.moveTo).call(ctx, x * scale, y * scale);
      drawing = true;
    });
    ctx.stroke();
  }
  ctx.setLineDash([]);
  const close = obstacles.filter((o) => o.gap !== null && o.gap <= NEAR);
  ctx.fillStyle = "rgba(166, 206, 227, 0.6)";
  for (const o of close) {
    ctx.beginPath();
    ctx.arc(o.centre[0] * scale, o.centre[1] * scale, o.radius * scale, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
  }
  ctx.restore();
  const gaps = obstacles.filter((o) => o.gap !== null).map((o) => `${o.gap.toFixed(2)} at t=${o.t.toFixed(1)}`);
  info.append(el("p", { id: "trial-obstacles", text: `${obstacles.length} moving obstacle(s), tracks dashed; closest gap ${gaps.join(", ") || "none"} (discs: within ${NEAR} cells; gap < 0: inside the disc).` }));
}

function build() {
  const app = document.getElementById("app");
  app.append(el("h1", { text: "pathbench report" }), el("p", { text: DATA.provenance }),
    el("p", { class: "bound", id: "bound", text: DATA.bound }));
  const nav = el("nav");
  app.append(nav);
  for (const spec of DATA.tables) {
    nav.append(el("a", { href: "#section-" + spec.name, text: spec.title }));
    app.append(dataTable(spec));
  }
  nav.append(el("a", { href: "#section-trials", text: "Trials" }));
  const canvas = el("canvas", { id: "trial-canvas", width: "0", height: "0" });
  const info = el("div", { id: "trial-info", text: "Click a trial to draw its path on its map." });
  let selected = null;
  const trials = dataTable(DATA.trials, (i, tr) => {
    if (selected) selected.classList.remove("selected");
    selected = tr;
    tr.classList.add("selected");
    drawTrial(canvas, info, i);
  });
  const table = trials.querySelector(".scroll");
  const after = table.nextSibling; // the table and the trial view side by side, in its place
  trials.insertBefore(el("div", { class: "trial" }, table,
    el("div", { id: "trial-view" }, el("div", {}, canvas), info)), after);
  app.append(trials);
  if (DATA.figures.length) {
    nav.append(el("a", { href: "#section-figures", text: "Figures" }));
    const figures = el("section", { id: "section-figures" }, el("h2", { text: "Figures" }));
    for (const f of DATA.figures) {
      figures.append(el("figure", {}, el("img", { src: "data:image/png;base64," + f.png, alt: f.caption }),
        el("figcaption", { text: f.caption })));
    }
    app.append(figures);
  }
}

build();
