// SPDX-License-Identifier: Apache-2.0
// hympo's recording format (include/hympo/io/recording.hpp, docs/design.md "Recordings"):
// parse() checks a recording's structure and returns it with typed arrays per episode, or
// throws an Error that names the field that is wrong. No dependencies: the page and the node
// tests use it alike.

const SHAPES = new Set(["box", "sphere", "capsule", "cylinder", "plane", "polygon", "circle"]);

function fail(what) {
  throw new Error("hympo recording: " + what);
}

function numbers(a, n, what) {
  if (!Array.isArray(a)) fail(what + " is not an array");
  if (n !== undefined && a.length !== n) fail(what + " has " + a.length + " entries, expected " + n);
  for (let i = 0; i < a.length; ++i)
    if (a[i] !== null && typeof a[i] !== "number") fail(what + "[" + i + "] is not a number");
  return a;
}

/// A recording from its JSON text (or an already parsed object).
export function parse(input) {
  let r = input;
  if (typeof input === "string") {
    try {
      r = JSON.parse(input);
    } catch (e) {
      fail("not JSON (" + e.message + ")");
    }
  }
  if (r === null || typeof r !== "object") fail("not an object");
  if (r.format !== "hympo-recording") fail('"format" is ' + JSON.stringify(r.format) + ', expected "hympo-recording"');
  if (r.version !== 1) fail("version " + r.version + ", this viewer reads version 1");
  if (!Array.isArray(r.bodies)) fail('"bodies" is not an array');
  if (!Array.isArray(r.shapes)) fail('"shapes" is not an array');
  const nb = r.bodies.length;
  r.shapes.forEach((s, i) => {
    const where = "shapes[" + i + "]";
    if (!SHAPES.has(s.type)) fail(where + ".type " + JSON.stringify(s.type) + " is not one of " + [...SHAPES].join(", "));
    numbers(s.size, 3, where + ".size");
    numbers(s.color, 4, where + ".color");
    numbers(s.pos, 3, where + ".pos");
    numbers(s.quat, 4, where + ".quat");
    if (!Number.isInteger(s.body) || s.body < -1 || s.body >= nb)
      fail(where + ".body " + s.body + " is not -1 or a body index below " + nb);
    if (s.type === "polygon") {
      if (!Array.isArray(s.points) || s.points.length < 3) fail(where + " is a polygon with fewer than 3 points");
      s.points.forEach((p, k) => numbers(p, 2, where + ".points[" + k + "]"));
    }
  });
  for (const key of ["continuous", "categorical", "signals"]) if (!Array.isArray(r[key])) fail('"' + key + '" is not an array');
  r.categorical.forEach((c, i) => {
    if (typeof c.name !== "string" || !Array.isArray(c.choices) || c.choices.length < 2)
      fail("categorical[" + i + "] needs a name and at least two choices");
  });
  if (!Array.isArray(r.episodes) || r.episodes.length === 0) fail('"episodes" is empty');
  r.episodes = r.episodes.map((e, i) => {
    const where = "episodes[" + i + "]";
    const f = e.frames;
    if (!Number.isInteger(f) || f < 1) fail(where + ".frames is " + f);
    const steps = f - 1;
    numbers(e.poses, f * nb * 7, where + ".poses");
    numbers(e.reward, steps, where + ".reward");
    const lists = (key, n) => {
      if (!Array.isArray(e[key]) || e[key].length !== n) fail(where + "." + key + " needs " + n + " lists");
      return e[key].map((l, k) => Float64Array.from(numbers(l, steps, where + "." + key + "[" + k + "]")));
    };
    const categorical = lists("categorical", r.categorical.length).map((l, k) => {
      const K = r.categorical[k].choices.length;
      l.forEach((c, t) => {
        if (!Number.isInteger(c) || c < 0 || c >= K) fail(where + ".categorical[" + k + "][" + t + "] = " + c + " is not a choice of " + K);
      });
      return Int32Array.from(l);
    });
    return {
      frames: f,
      ret: e.return,
      poses: Float64Array.from(e.poses),
      reward: Float64Array.from(e.reward),
      continuous: lists("continuous", r.continuous.length),
      categorical,
      signals: lists("signals", r.signals.length),
    };
  });
  return r;
}

/// Body b's pose at frame t of episode e: {pos: [x, y, z], quat: [w, x, y, z]}.
export function pose(rec, e, t, b) {
  const p = rec.episodes[e].poses, o = (t * rec.bodies.length + b) * 7;
  return { pos: [p[o], p[o + 1], p[o + 2]], quat: [p[o + 3], p[o + 4], p[o + 5], p[o + 6]] };
}

/// The steps at which categorical dimension k changes its choice, with the new choice.
export function switches(rec, e, k) {
  const c = rec.episodes[e].categorical[k], out = [];
  for (let t = 1; t < c.length; ++t) if (c[t] !== c[t - 1]) out.push({ step: t, choice: c[t] });
  return out;
}
