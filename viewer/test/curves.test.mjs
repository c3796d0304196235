// SPDX-License-Identifier: Apache-2.0
// The learning-curves tab's parsing and statistics (src/curves.js), against values computed
// here by hand: runs grouped by their name without the seed, the mean and the band over the
// env steps every seed of a group evaluated at, a bad file refused naming its row.
import { test } from "node:test";
import assert from "node:assert/strict";
import { groupCurves, parseCurve } from "../src/curves.js";

const csv = (rows) => ["env_steps,learner_steps,eval_return", ...rows.map((r) => r.join(","))].join("\n") + "\n";

test("runs are grouped by name without the seed; mean, lowest and highest per common env step", () => {
  const runs = [
    parseCurve(csv([[1000, 0, -1], [2000, 1000, 0.5], [3000, 2000, 1], [3000, 2000, 1]]), "goal/runs/hybrid_seed1.csv"),
    parseCurve(csv([[1000, 0, -3], [2000, 1000, 0.25], [3000, 2000, 0]]), "goal/runs/hybrid_seed2.csv"),
    parseCurve(csv([[1000, 0, 2], [2000, 1000, 2.25]]), "goal/runs/hybrid_seed3.csv"),
    parseCurve(csv([[1000, 0, 7], [2000, 1000, 8]]), "goal/runs/argmax_seed1.csv"),
  ];
  assert.equal(runs[0].group, "goal/hybrid");
  assert.equal(runs[1].seed, 2);
  const g = groupCurves(runs, "eval_return");
  assert.deepEqual(g.map((x) => x.name), ["goal/argmax", "goal/hybrid"]);
  const h = g[1];
  assert.equal(h.runs.length, 3);
  assert.deepEqual(h.x, [1000, 2000]);  // seed 3 stops at 2000
  assert.deepEqual(h.mean, [(-1 - 3 + 2) / 3, (0.5 + 0.25 + 2.25) / 3]);
  assert.deepEqual(h.lo, [-3, 0.25]);
  assert.deepEqual(h.hi, [2, 2.25]);
  assert.deepEqual(h.runs[0].x, [1000, 2000, 3000]);  // the repeated last row counted once
  assert.deepEqual(g[0].mean, [7, 8]);
});

test("a curve without env_steps, or with a short row, is refused naming it", () => {
  assert.throws(() => parseCurve("a,b\n1,2\n", "x.csv"), /x\.csv: no env_steps column/);
  assert.throws(() => parseCurve("env_steps,eval_return\n1,2\n3\n", "y.csv"), /y\.csv: row 3 has 1 cells, the header 2/);
});
