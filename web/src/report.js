// evogait's report: the runs' configuration, learning curves, the optimizer's own state, the
// comparison of several runs, the best individual's time series and its 3-D replay, from the
// report data (ReportData in C++). A report file inlines it; the dashboard fetches it and feeds
// each new generation through update(), so the page grows while a run learns.
import { lineChart, PALETTE } from './charts.js';
import { comparison } from './compare.js';
import { optimizerPanels } from './panels.js';
import { ReplayView } from './replay.js';

export function h(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v; else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}

export function fmt(v) {
  if (typeof v === 'number') return Number.isInteger(v) ? String(v) : String(Number(v.toPrecision(5)));
  if (typeof v === 'boolean') return v ? 'yes' : 'no';
  if (v === null || v === undefined) return '';
  // Per-foot and per-servo shares: the numbers, rounded like the others.
  if (Array.isArray(v) && v.every((x) => typeof x === 'number')) return v.map(fmt).join(', ');
  return typeof v === 'object' ? JSON.stringify(v) : String(v);
}

function kvTable(rows) {
  const t = h('table', { class: 'kv' });
  for (const [k, v] of rows) t.append(h('tr', {}, h('th', {}, k), h('td', {}, fmt(v))));
  return t;
}

function runSummary(run) {
  const s = run.summary, r = run.config.resolved ?? {};
  const box = h('div', { class: 'run' }, h('h3', {}, run.name));
  box.append(kvTable([
    ...(s.status ? [['status', s.status], ['generations', s.generations]] : []),
    ['robot', s.robot], ['gait', s.gait], ['optimizer', s.optimizer], ['fitness', s.fitness],
    ['seed', run.config.seed], ['evaluations', s.evaluations], ['episodes', s.episodes],
    ['wall time (s)', s.wall_s], ['stop reason', s.stop_reason], ['best fitness', s.best_fitness],
    ['best speed (m/s)', s.best_speed_mps], ['fell', s.fell], ['non-foot contact', s.non_foot_contact],
    ['unstable evaluations', s.unstable], ['episode (s)', r.episode_s], ['workers', r.workers],
    ['version', r.version],
  ]));
  box.append(h('details', {}, h('summary', {}, 'configuration (JSON)'),
    h('pre', {}, JSON.stringify(run.config, null, 2))));
  box.append(h('details', {}, h('summary', {}, 'best genome'),
    kvTable(Object.entries(run.parameters))));
  box.append(h('details', {}, h('summary', {}, 'best individual: metrics'),
    kvTable(Object.entries(run.best?.metrics ?? {}))));
  return box;
}

// The learning curves of every run (all runs overlaid first when there are several), against
// evaluations or wall time: {el, update()} (update redraws from the logs as they are now).
function learningCharts(data, axis) {
  const box = h('div', { class: 'charts' });
  const xKey = axis === 'wall' ? 'wall_s' : 'evaluations';
  const xLabel = axis === 'wall' ? 'wall time (s)' : 'evaluations';
  const charts = [];
  const add = (make) => {
    const c = lineChart(make());
    charts.push({ c, make });
    box.append(c.el);
  };
  if (data.runs.length > 1) {
    add(() => ({
      title: 'best so far, all runs', xLabel, yLabel: 'fitness', id: 'all-best',
      series: data.runs.map((r, i) => ({ name: r.name, x: r.log[xKey], y: r.log.best,
        color: PALETTE[i % PALETTE.length], source: `runs/${i}/log/best`, width: 2 })),
    }));
    add(() => ({
      title: 'mean of each generation, all runs', xLabel, yLabel: 'fitness', id: 'all-mean',
      series: data.runs.map((r, i) => ({ name: r.name, x: r.log[xKey], y: r.log.mean,
        color: PALETTE[i % PALETTE.length], source: `runs/${i}/log/mean` })),
    }));
  }
  data.runs.forEach((r, i) => {
    add(() => {
      const L = r.log;
      return {
        title: `${r.name}: learning curve`, xLabel, yLabel: 'fitness', id: `learning-${i}`,
        bands: [{ name: 'mean ± sd', x: L[xKey], lo: L.mean.map((m, k) => m - L.sd[k]),
          hi: L.mean.map((m, k) => m + L.sd[k]), color: PALETTE[0] }],
        series: [
          { name: 'best so far', x: L[xKey], y: L.best, color: PALETTE[3], width: 2.2,
            source: `runs/${i}/log/best` },
          { name: 'best of generation', x: L[xKey], y: L.generation_best, color: PALETTE[2],
            width: 1.2, source: `runs/${i}/log/generation_best` },
          { name: 'mean', x: L[xKey], y: L.mean, color: PALETTE[0], width: 1.2, dash: '4 2',
            source: `runs/${i}/log/mean` },
        ],
      };
    });
  });
  return {
    el: box,
    update() {
      for (const { c, make } of charts) c.setData(make(), { keepView: true });
    },
  };
}

function seriesCharts(run, index, cursors) {
  const s = run.replay.series, t = s.time;
  const box = h('div', { class: 'charts' });
  const src = (k) => `runs/${index}/replay/series/${k}`;
  const add = (opts) => {
    const c = lineChart({ ...opts, xLabel: 'time (s)', cursor: true });
    cursors.push(c);
    box.append(c.el);
  };
  add({ title: 'forward position', yLabel: 'm', series: [{ x: t, y: s.forward, color: PALETTE[0],
    source: src('forward') }] });
  add({ title: 'forward speed', yLabel: 'm/s', series: [{ x: t, y: s.speed, color: PALETTE[1],
    source: src('speed') }] });
  add({ title: 'torso height', yLabel: 'm', series: [{ x: t, y: s.height, color: PALETTE[2],
    source: src('height') }] });
  add({ title: 'torso roll, pitch, yaw', yLabel: 'rad', series: ['roll', 'pitch', 'yaw'].map(
    (k, i) => ({ name: k, x: t, y: s[k], color: PALETTE[3 + i], source: src(k) })) });
  const names = Object.keys(s.joints);
  add({ title: 'joint angles', yLabel: 'rad', width: 1120, height: 320, series: names.map(
    (n, i) => ({ name: n, x: t, y: s.joints[n], color: PALETTE[i % PALETTE.length], width: 1.2,
      source: `runs/${index}/replay/series/joints/${n}` })) });
  return box;
}

// Appends `log` (LogJson of the new generations) to `into`, column by column; a counter new to
// either side is padded with nulls.
export function appendLog(into, log) {
  const before = into.generation.length, added = log.generation.length;
  for (const [k, v] of Object.entries(log)) if (k !== 'stats') into[k] = (into[k] ?? []).concat(v);
  into.stats = into.stats ?? {};
  const names = new Set([...Object.keys(into.stats), ...Object.keys(log.stats ?? {})]);
  for (const k of names) {
    const old = into.stats[k] ?? new Array(before).fill(null);
    into.stats[k] = old.concat(log.stats?.[k] ?? new Array(added).fill(null));
  }
}

// Draws the report of `data` into `app`. Returns {update(index, run, log), showBest(index)}
// for a page that grows: `run` replaces run index's summary, `log` is appended to its log.
export function renderReport(app, data, { header = true, bestNote = null } = {}) {
  if (header) {
    app.append(h('header', {}, h('h1', {}, 'evogait report: ' + data.runs.map((r) => r.name)
      .join(', ')), h('div', { class: 'gen' }, data.generator)));
  }
  const main = h('main');
  app.append(main);
  if (bestNote) main.append(bestNote);

  const runs = h('section', { id: 'runs' }, h('h2', {}, data.runs.length > 1 ? 'Runs' : 'Run'));
  const summaries = data.runs.map((r) => runSummary(r));
  runs.append(...summaries);
  main.append(runs);

  if (data.sweep && Array.isArray(data.sweep.columns)) {
    // A sweep's table: {"title", "caption", "columns": [...], "rows": [[...], ...]}.
    const t = h('table', { class: 'sweep' },
      h('tr', {}, ...data.sweep.columns.map((c) => h('th', {}, c))));
    for (const row of data.sweep.rows ?? []) {
      t.append(h('tr', {}, ...row.map((v) => h('td', {}, fmt(v)))));
    }
    const box = h('section', { id: 'sweep' },
      h('h2', {}, data.sweep.title ? `Sweep: ${data.sweep.title}` : 'Sweep'), t);
    if (data.sweep.caption) box.append(h('p', { class: 'caption' }, data.sweep.caption));
    main.append(box);
  }

  const curves = h('section', { id: 'learning' }, h('h2', {}, 'Learning curves'));
  const toggle = h('div', { class: 'toggle' }, 'x axis: ');
  const bEval = h('button', { id: 'axis-evaluations', class: 'on' }, 'evaluations');
  const bWall = h('button', { id: 'axis-wall' }, 'wall time');
  toggle.append(bEval, bWall);
  curves.append(toggle);
  const compareBox = h('div', { id: 'compare' });
  const panelsBox = h('section', { id: 'optimizer' }, h('h2', {}, 'Optimizer state'));
  let axis = 'evaluations', learning = null, panels = [];
  const drawAll = () => {
    const xKey = axis === 'wall' ? 'wall_s' : 'evaluations';
    const xLabel = axis === 'wall' ? 'wall time (s)' : 'evaluations';
    const next = learningCharts(data, axis);
    if (learning) learning.el.replaceWith(next.el); else curves.append(next.el);
    learning = next;
    const cmp = comparison(data, xKey, xLabel);
    compareBox.replaceChildren(...(cmp ? [h('h3', {}, 'Repeats and settings'), cmp.el] : []));
    panels = data.runs.map((r, i) => optimizerPanels(r, i, xKey, xLabel));
    panelsBox.replaceChildren(h('h2', {}, 'Optimizer state'), ...panels.map((p) => p.el));
    panelsBox.style.display = panels.every((p) => p.empty) ? 'none' : '';
    bEval.classList.toggle('on', axis !== 'wall');
    bWall.classList.toggle('on', axis === 'wall');
  };
  bEval.addEventListener('click', () => { axis = 'evaluations'; drawAll(); });
  bWall.addEventListener('click', () => { axis = 'wall'; drawAll(); });
  curves.append(compareBox);
  main.append(curves, panelsBox);
  drawAll();
  performance.mark('evogait-curves');

  const best = h('section', { id: 'best' }, h('h2', {}, 'Best individual'));
  main.append(best);
  let select = null;
  if (data.runs.length > 1) {
    select = h('select', { id: 'run-select' });
    data.runs.forEach((r, i) => select.append(h('option', { value: String(i) }, r.name)));
    best.append(h('label', {}, 'run ', select));
  }
  const body = h('div');
  best.append(body);
  let view = null, generation = 0;
  const show = (i) => {
    body.replaceChildren();
    const run = data.runs[i];
    if (view) view.dispose?.();
    view = null;
    if (!run.replay) {
      body.append(h('p', { class: 'warn' }, 'No individual to replay: the run stopped before ' +
        'its first generation was complete.'));
      window.evogaitReady = true;
      return;
    }
    const m = run.replay.metrics;
    body.append(h('p', {}, `Replayed on nominal physics: ${fmt(m.torso_forward)} m forward in ` +
      `${fmt(m.duration)} s (${fmt(m.mean_speed)} m/s), fell: ${fmt(m.fell)}.`));
    const cursors = [];
    const replayBox = h('div');
    body.append(replayBox);
    body.append(seriesCharts(run, i, cursors));
    // The 3-D view after the page's first paint, so the text and curves show at once while
    // WebGL (software in headless chromium) sets up. Ready once it has drawn its first frame.
    const shown = ++generation;
    window.evogaitReady = false;
    const ready = () => { performance.mark('evogait-ready'); window.evogaitReady = true; };
    requestAnimationFrame(() => setTimeout(() => {
      if (shown !== generation) return;  // another run was chosen meanwhile
      try {
        view = new ReplayView(replayBox, run.replay, (t) => {
          for (const c of cursors) c.setCursor(t);
        }, ready, { label: run.name });
      } catch (e) {
        replayBox.append(h('p', { class: 'warn' }, `3-D replay unavailable: ${e.message}`));
        ready();
      }
    }, 0));
  };
  show(0);
  if (select) select.addEventListener('change', () => show(Number(select.value)));

  const redrawSummary = (index) => {
    const next = runSummary(data.runs[index]);
    summaries[index].replaceWith(next);
    summaries[index] = next;
  };
  return {
    update(index, row, log) {
      const run = data.runs[index];
      if (log && log.generation.length) appendLog(run.log, log);
      if (row) {
        Object.assign(run.summary, row);
        redrawSummary(index);
      }
      learning.update();
      for (const p of panels) p.update();
    },
    // Replaces run index with a newer copy of it (a better individual to replay).
    replaceRun(index, run) {
      data.runs[index] = run;
      redrawSummary(index);
      drawAll();
      if (!select || Number(select.value) === index) show(index);
    },
  };
}
