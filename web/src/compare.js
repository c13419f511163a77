// Several runs compared as seed 002 does (its Appendix F plots): runs that differ only in their
// seed are repeats of one setting, drawn as the median of their best-so-far curves with the
// quartiles as a band, beside a table of each setting's results.
import { lineChart, PALETTE } from './charts.js';

const IGNORED = new Set(['seed', 'workers', 'resolved']);

// The setting a run repeats: its configuration without the seed and the worker count.
function settingKey(run) {
  const c = run.config ?? {};
  return JSON.stringify(Object.keys(c).sort().filter((k) => !IGNORED.has(k)).map((k) => [k, c[k]]));
}

// A sweep's run names end in " seed=N" (then " #id"); other names are kept whole.
function settingName(runs) {
  const strip = (n) => n.replace(/ #\d+( rank \d+)?$/, '').replace(/ seed=\d+$/, '');
  const names = [...new Set(runs.map((r) => strip(r.name)))];
  return names.length === 1 ? names[0] : `${names[0]} and ${names.length - 1} more`;
}

export function quantile(sorted, q) {
  if (!sorted.length) return NaN;
  const p = (sorted.length - 1) * q, i = Math.floor(p), f = p - i;
  return i + 1 < sorted.length ? sorted[i] + f * (sorted[i + 1] - sorted[i]) : sorted[i];
}

// The best so far of every run at each x of all of them (a step function: the last value at or
// before x; runs not started yet at x are left out), then its quartiles.
function quartileCurves(runs, xKey) {
  const xs = [...new Set(runs.flatMap((r) => r.log[xKey]))].sort((a, b) => a - b);
  const q1 = [], med = [], q3 = [];
  const at = runs.map(() => -1);
  for (const x of xs) {
    const values = [];
    runs.forEach((r, k) => {
      const X = r.log[xKey];
      while (at[k] + 1 < X.length && X[at[k] + 1] <= x) at[k]++;
      if (at[k] >= 0) values.push(r.log.best[at[k]]);
    });
    values.sort((a, b) => a - b);
    q1.push(quantile(values, 0.25));
    med.push(quantile(values, 0.5));
    q3.push(quantile(values, 0.75));
  }
  return { x: xs, q1, med, q3 };
}

export function settingGroups(runs) {
  const groups = new Map();
  runs.forEach((r, i) => {
    const k = settingKey(r);
    if (!groups.has(k)) groups.set(k, []);
    groups.get(k).push({ run: r, index: i });
  });
  return [...groups.values()].map((members) => ({
    name: settingName(members.map((m) => m.run)), members,
  }));
}

const fmt = (v) => (Number.isFinite(v) ? String(Number(v.toPrecision(4))) : '');

// {el} with the quartile chart (when a setting has repeats) and the settings table, or null
// when every run is a setting of its own and there are fewer than two.
export function comparison(data, xKey, xLabel) {
  const groups = settingGroups(data.runs);
  if (data.runs.length < 2) return null;
  const box = document.createElement('div');
  box.className = 'compare';
  if (groups.some((g) => g.members.length > 1)) {
    const series = [], bands = [];
    groups.forEach((g, i) => {
      const q = quartileCurves(g.members.map((m) => m.run), xKey);
      const color = PALETTE[i % PALETTE.length];
      const label = `${g.name} (${g.members.length} run${g.members.length > 1 ? 's' : ''})`;
      series.push({ name: `${label}: median`, x: q.x, y: q.med, color, width: 2,
        source: `compare/${i}/median` });
      if (g.members.length > 1) {
        bands.push({ name: `${label}: quartiles`, x: q.x, lo: q.q1, hi: q.q3, color });
      }
    });
    box.append(lineChart({ title: 'best so far across repeats: median and quartiles', xLabel,
      yLabel: 'fitness', series, bands, width: 1120, height: 340, id: 'compare' }).el);
  }
  // The table: one row per setting, as seed 002's tables give a configuration's runs.
  const t = document.createElement('table');
  t.className = 'sweep compare-table';
  const head = ['setting', 'runs', 'best f (median)', 'best f (quartiles)', 'best f (max)',
    'evaluations (median)', 'wall s (median)', 'fell'];
  t.insertRow().append(...head.map((h) => Object.assign(document.createElement('th'),
    { textContent: h })));
  for (const g of groups) {
    const best = g.members.map((m) => m.run.summary.best_fitness).sort((a, b) => a - b);
    const evals = g.members.map((m) => m.run.summary.evaluations).sort((a, b) => a - b);
    const wall = g.members.map((m) => m.run.summary.wall_s).sort((a, b) => a - b);
    const fell = g.members.filter((m) => m.run.summary.fell).length;
    const row = t.insertRow();
    for (const v of [g.name + ' (' + g.members.map((m) => m.run.name.match(/#\d+/)?.[0] ??
      m.run.name).join(', ') + ')', g.members.length, fmt(quantile(best, 0.5)),
    `${fmt(quantile(best, 0.25))} .. ${fmt(quantile(best, 0.75))}`, fmt(best[best.length - 1]),
    fmt(quantile(evals, 0.5)), fmt(quantile(wall, 0.5)), `${fell} of ${g.members.length}`]) {
      row.insertCell().textContent = String(v);
    }
  }
  box.append(t);
  return { el: box };
}
