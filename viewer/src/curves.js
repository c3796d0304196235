// SPDX-License-Identifier: Apache-2.0
// Learning curves: the CSV files a run writes (TrainOptions::csv_path, <out>/<task>/runs/
// <variant>_seed<k>.csv: a header, then one row per periodic evaluation with env_steps and
// eval_return among the columns), grouped by run name without its seed, each group drawn as its
// seeds' thin lines, their mean and the band between their lowest and highest. No DOM here
// but draw(), so node tests the parsing and the statistics.

/// One run's curve from its CSV text; `path` names it ("goal/runs/hybrid_seed3.csv").
export function parseCurve(text, path) {
  const lines = text.split(/\r?\n/).filter((l) => l.trim() !== "");
  if (lines.length < 1) throw new Error(`${path}: empty`);
  const header = lines[0].split(",").map((h) => h.trim());
  if (!header.includes("env_steps")) throw new Error(`${path}: no env_steps column (is it a hympo curve.csv?)`);
  const columns = Object.fromEntries(header.map((h) => [h, []]));
  lines.slice(1).forEach((line, i) => {
    const cells = line.split(",");
    if (cells.length !== header.length)
      throw new Error(`${path}: row ${i + 2} has ${cells.length} cells, the header ${header.length}`);
    header.forEach((h, k) => columns[h].push(cells[k].trim() === "" ? NaN : Number(cells[k])));
  });
  const base = path.replace(/\\/g, "/").replace(/\.csv$/i, "");
  const m = base.match(/^(.*)_seed(\d+)$/);
  const group = (m ? m[1] : base).replace(/\/runs\//, "/").replace(/^.*\/([^/]+\/[^/]+)$/, "$1");
  return { path, group, seed: m ? Number(m[2]) : null, columns };
}

/// The groups of `runs` for `column`: { name, runs: [{ seed, x, y }], x, mean, lo, hi }, where
/// x holds the env steps every run of the group evaluated at (a run's last row repeats its
/// final evaluation at the same env steps: the last value there is kept).
export function groupCurves(runs, column) {
  const byName = new Map();
  for (const r of runs) {
    if (!(column in r.columns)) continue;
    const xs = r.columns.env_steps, ys = r.columns[column];
    const at = new Map();
    xs.forEach((x, i) => { if (Number.isFinite(ys[i])) at.set(x, ys[i]); });
    if (!byName.has(r.group)) byName.set(r.group, []);
    byName.get(r.group).push({ seed: r.seed, at });
  }
  const groups = [];
  for (const [name, members] of byName) {
    const common = [...members[0].at.keys()].filter((x) => members.every((m) => m.at.has(x))).sort((a, b) => a - b);
    const mean = [], lo = [], hi = [];
    for (const x of common) {
      const v = members.map((m) => m.at.get(x));
      mean.push(v.reduce((a, b) => a + b, 0) / v.length);
      lo.push(Math.min(...v));
      hi.push(Math.max(...v));
    }
    const list = members.map((m) => {
      const x = [...m.at.keys()].sort((a, b) => a - b);
      return { seed: m.seed, x, y: x.map((k) => m.at.get(k)) };
    });
    groups.push({ name, runs: list, x: common, mean, lo, hi });
  }
  return groups.sort((a, b) => a.name.localeCompare(b.name));
}

/// Draws the groups on a 2-D canvas context of size W x H (device pixels; `px` = one CSS pixel).
export function draw(ctx, W, H, groups, column, palette, px = 1) {
  ctx.clearRect(0, 0, W, H);
  ctx.font = `${12 * px}px system-ui`;
  if (!groups.length) {
    ctx.fillStyle = "#888";
    ctx.fillText("open one or more curve CSV files (or a results folder)", 20 * px, 30 * px);
    return;
  }
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (const g of groups)
    for (const r of g.runs)
      r.x.forEach((x, i) => {
        x0 = Math.min(x0, x); x1 = Math.max(x1, x);
        y0 = Math.min(y0, r.y[i]); y1 = Math.max(y1, r.y[i]);
      });
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) { y1 = y0 + 1; y0 -= 1; }
  const pad = 0.05 * (y1 - y0);  // lines at the extremes stay off the frame
  y0 -= pad;
  y1 += pad;
  const L = 70 * px, R = 16 * px, T = 16 * px, B = 40 * px;
  const sx = (x) => L + ((W - L - R) * (x - x0)) / (x1 - x0);
  const sy = (y) => H - B - ((H - T - B) * (y - y0)) / (y1 - y0);
  ctx.strokeStyle = "#555";
  ctx.lineWidth = px;
  ctx.strokeRect(L, T, W - L - R, H - T - B);
  ctx.fillStyle = "#aaa";
  for (let k = 0; k <= 4; ++k) {
    const y = y0 + ((y1 - y0) * k) / 4, x = x0 + ((x1 - x0) * k) / 4;
    ctx.fillText(y.toPrecision(3), 4 * px, sy(y) + 4 * px);
    const label = x >= 1000 ? `${(x / 1000).toPrecision(3)}k` : String(x);
    ctx.fillText(label, Math.min(sx(x) - 12 * px, W - ctx.measureText(label).width - 2 * px), H - B + 16 * px);
  }
  ctx.fillText(`${column} against env steps`, L, H - 8 * px);
  groups.forEach((g, k) => {
    const c = palette[k % palette.length];
    if (g.runs.length > 1 && g.x.length > 1) {  // the band between the seeds' lowest and highest
      ctx.globalAlpha = 0.18;
      ctx.fillStyle = c;
      ctx.beginPath();
      g.x.forEach((x, i) => (i ? ctx.lineTo(sx(x), sy(g.hi[i])) : ctx.moveTo(sx(x), sy(g.hi[i]))));
      for (let i = g.x.length - 1; i >= 0; --i) ctx.lineTo(sx(g.x[i]), sy(g.lo[i]));
      ctx.closePath();
      ctx.fill();
      ctx.globalAlpha = 1;
    }
    ctx.strokeStyle = c;
    ctx.globalAlpha = 0.45;
    ctx.lineWidth = px;
    for (const r of g.runs) {
      ctx.beginPath();
      r.x.forEach((x, i) => (i ? ctx.lineTo(sx(x), sy(r.y[i])) : ctx.moveTo(sx(x), sy(r.y[i]))));
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
    ctx.lineWidth = 3 * px;
    ctx.beginPath();
    g.x.forEach((x, i) => (i ? ctx.lineTo(sx(x), sy(g.mean[i])) : ctx.moveTo(sx(x), sy(g.mean[i]))));
    ctx.stroke();
    ctx.fillStyle = c;
    ctx.fillRect(L + 10 * px, T + (8 + 18 * k) * px, 12 * px, 12 * px);
    ctx.fillStyle = "#ddd";
    ctx.fillText(`${g.name} (${g.runs.length} seed${g.runs.length > 1 ? "s" : ""})`, L + 28 * px, T + (18 + 18 * k) * px);
  });
}
