// The behaviour of the page `batsusp explore` writes (batsusp/tools/explore.py builds the
// Bokeh models and calls bx_init once the document is ready). One ColumnDataSource `src` holds a
// row per design; its `selected.indices` is THE selection, shared by the scatter (box, lasso),
// the parallel coordinates (brushes) and the table (which lists it). Filters are an IndexFilter
// on the scatter and the lines. Every other callback calls window.__bx.on(what, cb_obj, cb_data).

function bx_init(m, meta, arrays) {
  const D = m.src.data;
  const n = meta.n;
  const S = {brushes: new Map(), pass: new Uint8Array(n).fill(1), picked: -1, from_brush: false, commands: ""};
  window.__bx = S;

  const VERDICT = ["#d62728", "#ff7f0e", "#2ca02c"];  // feasible under no / some / all inputs
  const VIRIDIS = ["#440154", "#482878", "#3e4989", "#31688e", "#26828e", "#1f9e89", "#35b779", "#6ece58", "#b5de2b", "#fde725"];
  const RDBU = ["#b2182b", "#d6604d", "#f4a582", "#fddbc7", "#f7f7f7", "#d1e5f0", "#92c5de", "#4393c3", "#2166ac"];
  const esc = (t) => String(t).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;").replace(/"/g, "&quot;");
  const num = (v) => (v == null || !isFinite(v)) ? "—" : String(Number(Number(v).toPrecision(5)));
  const decode = (seg, i) => {
    const codes = arrays[seg.codes], off = arrays[seg.offsets];
    const out = [];
    for (let k = off[i]; k < off[i + 1]; k++) out.push(seg.vocab[codes[k]]);
    return out;
  };
  const n_ok = new Uint8Array(n);
  meta.inputs.forEach((_, k) => { const f = D["_ok" + k]; for (let i = 0; i < n; i++) n_ok[i] += f[i]; });

  // ---------------------------------------------------------------- filters
  function compute_pass() {
    const act = m.checks.active;
    const flags = act.map((k) => D["_f" + k]);
    const idx = [], rest = [];
    for (let i = 0; i < n; i++) {
      let ok = 1;
      for (const f of flags) if (!f[i]) { ok = 0; break; }
      S.pass[i] = ok;
      (ok ? idx : rest).push(i);
    }
    m.fview.indices = idx;
    m.rest.indices = rest;
    return idx.length;
  }

  // ---------------------------------------------------------------- parallel coordinates
  const axes = meta.axes;
  const norm = axes.map((a) => {
    const v = D[a], out = new Float32Array(n);
    const vocab = meta.categorical[a];
    if (vocab) {
      const L = vocab.length;
      for (let i = 0; i < n; i++) out[i] = L > 1 ? v[i] / (L - 1) : 0.5;
      return {v: out, lo: 0, hi: L - 1, vocab};
    }
    let lo = Infinity, hi = -Infinity;
    for (let i = 0; i < n; i++) if (isFinite(v[i])) { lo = Math.min(lo, v[i]); hi = Math.max(hi, v[i]); }
    for (let i = 0; i < n; i++) out[i] = !isFinite(v[i]) ? NaN : (hi > lo ? (v[i] - lo) / (hi - lo) : 0.5);
    return {v: out, lo, hi, vocab: null};
  });
  {
    const tx = [], ty = [], tt = [];
    norm.forEach((a, k) => {
      if (a.vocab) a.vocab.forEach((s, c) => { tx.push(k); ty.push(a.vocab.length > 1 ? c / (a.vocab.length - 1) : 0.5); tt.push(s); });
      else if (isFinite(a.lo)) { tx.push(k, k); ty.push(0, 1); tt.push(num(a.lo), num(a.hi)); }
    });
    m.ticks.data = {x: tx, y: ty, text: tt};
  }
  function brushed() {
    const out = [];
    for (let i = 0; i < n; i++) {
      let ok = true;
      for (const [k, [lo, hi]] of S.brushes) { const y = norm[k].v[i]; if (!(y >= lo && y <= hi)) { ok = false; break; } }
      if (ok) out.push(i);
    }
    return out;
  }
  function draw_brushes() {
    const l = [], r = [], b = [], t = [];
    for (const [k, [lo, hi]] of S.brushes) { l.push(k - 0.12); r.push(k + 0.12); b.push(lo); t.push(hi); }
    m.brush.data = {left: l, right: r, bottom: b, top: t};
  }
  function polyline(rows) {  // the designs' lines as one line, NaN between designs
    const K = axes.length, x = new Float64Array(rows.length * (K + 1)), y = new Float64Array(rows.length * (K + 1));
    let p = 0;
    for (const i of rows) {
      for (let k = 0; k < K; k++) { x[p] = k; y[p++] = norm[k].v[i]; }
      x[p] = NaN; y[p++] = NaN;
    }
    return {x, y};
  }
  function lines() {
    const rows = arrays[meta.lines], sel = selected_mask();
    const bg = [], fg = [];
    for (const i of rows) {
      if (!S.pass[i]) continue;
      bg.push(i);
      if (sel && sel[i]) fg.push(i);
    }
    m.pc_bg.data = polyline(bg);
    m.pc_fg.data = polyline(fg);
  }

  // ---------------------------------------------------------------- selection
  function selecting() { return S.brushes.size > 0 || m.src.selected.indices.length > 0; }
  function selected_mask() {
    if (!selecting()) return null;
    const s = new Uint8Array(n);
    for (const i of m.src.selected.indices) s[i] = 1;
    return s;
  }

  // ---------------------------------------------------------------- scatter: axes, colours, Pareto front
  function set_axes() {
    const x = m.xsel.value, y = m.ysel.value;
    const X = D[x], Y = D[y];
    for (let i = 0; i < n; i++) { D._x[i] = X[i]; D._y[i] = Y[i]; }
    m.xaxis.axis_label = x;
    m.yaxis.axis_label = y;
    m.table.columns[2].title = x;
    m.table.columns[3].title = y;
  }
  function colours() {
    const mode = m.csel.value, C = D._color;
    if (mode === "verdict") {
      for (let i = 0; i < n; i++) C[i] = VERDICT[D._verdict[i]];
      m.legend.text = "<b>colour</b>: <span style='color:#2ca02c'>●</span> feasible under all inputs, " +
        "<span style='color:#ff7f0e'>●</span> some, <span style='color:#d62728'>●</span> none; " +
        "○ Pareto front of the two axes among the designs feasible under all inputs that pass the filters.";
      return;
    }
    const v = D[mode];
    const margin = mode.split(": ").pop().startsWith("margin_");
    let lo = Infinity, hi = -Infinity;
    for (let i = 0; i < n; i++) if (isFinite(v[i])) { lo = Math.min(lo, v[i]); hi = Math.max(hi, v[i]); }
    let pal = VIRIDIS;
    if (margin) { const lim = Math.max(Math.abs(lo), Math.abs(hi)) || 1; lo = -lim; hi = lim; pal = RDBU; }
    else if (mode.split(": ").pop().startsWith("p_feasible")) { lo = 0; hi = 1; }
    for (let i = 0; i < n; i++) {
      if (!isFinite(v[i])) { C[i] = "#bbbbbb"; continue; }
      const t = hi > lo ? (v[i] - lo) / (hi - lo) : 0.5;
      C[i] = pal[Math.min(pal.length - 1, Math.max(0, Math.floor(t * pal.length)))];
    }
    const bar = pal.map((c) => `<span style='color:${c}'>█</span>`).join("");
    m.legend.text = `<b>colour</b>: ${esc(mode)}<br>${num(lo)} ${bar} ${num(hi)}` +
      (margin ? "<br>red: the requirement fails (margin < 0)" : "") + "<br>grey: no value";
  }
  function pareto() {
    const x = m.xsel.value, y = m.ysel.value;
    const sx = meta.sense[x] || 1, sy = meta.sense[y] || 1;
    const cand = [];
    for (let i = 0; i < n; i++) {
      if (S.pass[i] && D._verdict[i] === 2 && isFinite(D._x[i]) && isFinite(D._y[i])) cand.push(i);
    }
    const a = (i) => sx * D._x[i], b = (i) => sy * D._y[i];
    cand.sort((i, j) => a(i) - a(j) || b(i) - b(j));
    const front = [];
    let best = Infinity, fa = NaN, fb = NaN;
    for (const i of cand) {
      if (b(i) < best) { front.push(i); best = b(i); fa = a(i); fb = b(i); }
      else if (a(i) === fa && b(i) === fb) front.push(i);  // a twin of a front point: neither dominates
    }
    front.sort((i, j) => D._x[i] - D._x[j]);
    m.pareto.data = {x: front.map((i) => D._x[i]), y: front.map((i) => D._y[i]), row: front,
                     design_id: front.map((i) => D.design_id[i])};
    m.step.mode = sx > 0 ? "after" : "before";
  }

  // ---------------------------------------------------------------- table and counts
  function table() {
    const sel = selecting() ? m.src.selected.indices : null;
    const rows = [];
    if (sel) { for (const i of sel) if (S.pass[i]) rows.push(i); rows.sort((i, j) => i - j); }
    else for (let i = 0; i < n; i++) if (S.pass[i]) rows.push(i);
    const k = meta.inputs.length;
    const verdict = (i) => `${["none", "some", "all"][D._verdict[i]]} (${n_ok[i]}/${k})`;
    m.tsrc.selected.indices = [];
    m.tsrc.data = {row: rows, design_id: rows.map((i) => D.design_id[i]), verdict: rows.map(verdict),
                   x: rows.map((i) => D._x[i]), y: rows.map((i) => D._y[i]),
                   label: rows.map((i) => decode(meta.labels, i).join("; "))};
    return rows.length;
  }
  function counts(shown, listed) {
    let all = 0;
    for (let i = 0; i < n; i++) if (D._verdict[i] === 2) all++;
    const sel = selecting() ? `<b id="bx-selected">${listed}</b> selected (and passing the filters)` :
      `nothing selected: the table lists all <b id="bx-selected">${listed}</b>`;
    m.counts.text = `<div class="bx-counts"><b id="bx-shown">${shown}</b> of <b id="bx-total">${n}</b> designs ` +
      `pass the filters; ${sel}; <span id="bx-front">${m.pareto.data.row.length}</span> on the Pareto front; ` +
      `${all} feasible under all inputs.</div>`;
  }
  function refresh() {
    const shown = m.fview.indices.length;
    pareto();
    lines();
    counts(shown, table());
  }

  // ---------------------------------------------------------------- design card
  function card(i) {
    S.picked = i;
    const id = D.design_id[i];
    const label = decode(meta.labels, i).join("; ");
    const ver = meta.inputs.map((inp, k) => {
      const ok = D["_ok" + k][i];
      const reasons = decode(meta.reasons[inp], i);
      const margins = meta.margin_cols[inp].map((c) => [c.split(": ").pop(), D[c][i]]).filter(([, v]) => isFinite(v));
      return `<tr><td><b>${esc(inp)}</b></td><td class="${ok ? "bx-ok" : "bx-bad"}">${ok ? "✓ feasible" : "✗ not feasible"}</td>` +
        `<td>${reasons.map(esc).join("<br>")}${margins.length ? "<br>" : ""}` +
        margins.map(([c, v]) => `<span class="${v < 0 ? "bx-bad" : ""}">${esc(c)} ${num(v)}</span>`).join("<br>") + "</td></tr>";
    }).join("");
    const params = meta.param_cols.map((c) => {
      const vocab = meta.categorical[c];
      return `<tr><td>${esc(c)}</td><td>${esc(vocab ? vocab[D[c][i]] : num(D[c][i]))}</td></tr>`;
    }).join("");
    const fixed = Object.entries(meta.constant).map(([c, v]) => `<tr><td>${esc(c)}</td><td>${esc(v)}</td></tr>`).join("");
    S.commands = meta.commands.map((c) => c.replace("{id}", id)).join("\n");
    m.card.text = `<div class="bx-card" data-design-id="${esc(id)}"><div class="bx-title">design ` +
      `<code id="bx-card-id">${esc(id)}</code></div><div class="bx-label">${esc(label)}</div>` +
      `<table class="bx-tab">${ver}</table>` +
      `<div class="bx-h">parameters (those the sweep varies)</div><table class="bx-tab">${params}</table>` +
      `<details><summary>the same for every design</summary><table class="bx-tab">${fixed}</table></details>` +
      `<div class="bx-h">reproduce</div><pre id="bx-commands">${esc(S.commands)}</pre></div>`;
    m.pick.data = {x: [D._x[i]], y: [D._y[i]]};
    m.copy.disabled = false;
    m.copy.label = "Copy the two commands";
  }
  function copy() {
    const text = S.commands;
    const done = (how) => { S.copied = text; m.copy.label = `Copied (${how}) ✓`; };
    const fallback = () => {
      const t = document.createElement("textarea");
      t.value = text; document.body.appendChild(t); t.select();
      const ok = document.execCommand("copy");
      document.body.removeChild(t);
      if (ok) done("execCommand"); else m.copy.label = "Copy failed: select the commands above";
    };
    if (navigator.clipboard && window.isSecureContext) navigator.clipboard.writeText(text).then(() => done("clipboard"), fallback);
    else fallback();
  }

  // ---------------------------------------------------------------- events
  const handlers = {
    filter() { compute_pass(); refresh(); },
    axes() { set_axes(); colours(); m.src.change.emit(); refresh(); if (S.picked >= 0) card(S.picked); },
    selection() {
      if (!S.from_brush && S.brushes.size) { S.brushes.clear(); draw_brushes(); }
      S.from_brush = false;
      refresh();
    },
    tap(obj, data) {
      const hit = data.source.inspected.indices;
      if (hit.length) card(hit[0]);
    },
    brush(ev) {
      const g = ev.geometry;
      if (!ev.final || g.type !== "rect") return;
      const [x0, x1] = [Math.min(g.x0, g.x1), Math.max(g.x0, g.x1)];
      const [y0, y1] = [Math.min(g.y0, g.y1), Math.max(g.y0, g.y1)];
      let hit = false;
      axes.forEach((_, k) => { if (k >= x0 && k <= x1) { S.brushes.set(k, [y0, y1]); hit = true; } });
      if (!hit) return;
      draw_brushes();
      S.from_brush = true;
      m.src.selected.indices = brushed();
      if (S.from_brush) { S.from_brush = false; refresh(); }  // the same indices fire no change
    },
    table() {
      const j = m.tsrc.selected.indices;
      if (j.length) card(m.tsrc.data.row[j[0]]);
    },
    clear() { S.brushes.clear(); draw_brushes(); m.src.selected.indices = []; refresh(); },
    copy() { copy(); },
  };
  S.on = (what, obj, data) => handlers[what](obj, data);
  compute_pass();
  set_axes();
  colours();
  m.src.change.emit();
  refresh();
}
