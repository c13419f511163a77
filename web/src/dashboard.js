// The pages of `evogait dashboard`: the list of runs, and a run's report that grows with every
// generation another process records (server-sent events from the dashboard).
import { fmt, h, renderReport } from './report.js';

const COLUMNS = [
  ['id', 'id'], ['name', 'name'], ['status', 'status'], ['robot', 'robot'], ['gait', 'gait'],
  ['optimizer', 'optimizer'], ['fitness', 'fitness'], ['seed', 'seed'],
  ['generations', 'generations'], ['evaluations', 'evaluations'], ['best_fitness', 'best f'],
  ['best_speed_mps', 'best m/s'], ['wall_s', 'wall s'], ['updated', 'updated'], ['tags', 'tags'],
];

function header(boot, title, ...extra) {
  return h('header', {}, h('h1', {}, title),
    h('div', { class: 'gen' }, `${boot.generator}, database ${boot.db} (read-only)`), ...extra);
}

// A live stream that reopens itself (with `url()` asked again, so it resumes where it was)
// when the connection drops; `state` shows how it goes.
function stream(url, name, onData, state) {
  let source = null;
  const open = () => {
    source = new EventSource(url());
    source.addEventListener(name, (e) => {
      state.textContent = `live, updated ${new Date().toLocaleTimeString()}`;
      state.className = 'live on';
      onData(JSON.parse(e.data));
    });
    source.addEventListener('failure', (e) => {
      state.textContent = `the database could not be read: ${JSON.parse(e.data).message}`;
      state.className = 'live off';
    });
    source.onerror = () => {
      state.textContent = 'connection lost, retrying';
      state.className = 'live off';
      source.close();
      setTimeout(open, 2000);
    };
  };
  open();
}

function runsPage(app, boot) {
  const state = h('span', { class: 'live', id: 'live-state' }, 'connecting');
  app.append(header(boot, 'evogait dashboard', state));
  const main = h('main');
  app.append(main);
  const table = h('table', { class: 'sweep runs', id: 'runs-table' });
  main.append(h('section', {}, h('h2', {}, 'Runs'), table));
  const draw = (rows) => {
    table.replaceChildren(h('tr', {}, ...COLUMNS.map(([, t]) => h('th', {}, t))));
    for (const r of rows.slice().reverse()) {  // the newest first
      const tr = h('tr', { class: `status-${r.status}` });
      for (const [k] of COLUMNS) {
        const v = k === 'tags' ? r.tags.join(' ') : r[k];
        tr.append(h('td', {}, k === 'name' || k === 'id'
          ? h('a', { href: `runs/${r.id}` }, fmt(v)) : fmt(v)));
      }
      table.append(tr);
    }
    if (!rows.length) table.append(h('tr', {}, h('td', {}, 'no run yet')));
    window.evogaitReady = true;
  };
  fetch('api/runs').then((r) => r.json()).then(draw);
  stream(() => 'api/events', 'runs', draw, state);
}

// The run's header row (RunRowJson) as the report's summary keys.
function summaryOf(row) {
  const keys = ['status', 'generations', 'evaluations', 'episodes', 'best_fitness',
    'best_speed_mps', 'wall_s'];
  const s = Object.fromEntries(keys.map((k) => [k, row[k]]));
  s.stop_reason = row.stop_reason || row.status;
  return s;
}

async function runPage(app, boot) {
  const id = boot.run;
  const state = h('span', { class: 'live', id: 'live-state' }, 'connecting');
  const title = h('h1', {}, `run ${id}`);
  app.append(h('header', {}, h('a', { href: '../', class: 'back' }, '← all runs'), title,
    h('div', { class: 'gen' }, `${boot.generator}, database ${boot.db} (read-only)`), state));
  const response = await fetch(`../api/runs/${id}`);
  const data = await response.json();
  if (!response.ok) {
    app.append(h('main', {}, h('p', { class: 'warn' }, data.error ?? response.statusText)));
    window.evogaitReady = true;
    return;
  }
  const run = data.runs[0];
  title.textContent = run.name;
  document.title = `evogait dashboard: ${run.name}`;
  // A better individual than the one replayed: offered, not forced on someone watching.
  const note = h('p', { class: 'note', id: 'best-note', style: 'display: none' });
  const report = renderReport(app, data, { header: false, bestNote: note });
  let last = run.log.generation.at(-1) ?? 0;
  let shown = run.replay ? run.best?.fitness : null;
  window.evogaitLive = { events: 0, generations: run.log.generation.length };
  const refresh = async () => {
    const next = await (await fetch(`../api/runs/${id}`)).json();
    note.style.display = 'none';
    shown = next.runs[0].replay ? next.runs[0].best?.fitness : null;
    report.replaceRun(0, next.runs[0]);
    last = Math.max(last, next.runs[0].log.generation.at(-1) ?? 0);
  };
  stream(() => `../api/runs/${id}/events?after=${last}`, 'generations', ({ run: row, log }) => {
    // Only what is new (a reopened stream may repeat a generation).
    const keep = log.generation.map((g, i) => [g, i]).filter(([g]) => g > last).map(([, i]) => i);
    const pick = (a) => keep.map((i) => a[i]);
    const fresh = Object.fromEntries(Object.entries(log).filter(([k]) => k !== 'stats')
      .map(([k, v]) => [k, pick(v)]));
    fresh.stats = Object.fromEntries(Object.entries(log.stats ?? {}).map(([k, v]) => [k, pick(v)]));
    if (keep.length) last = fresh.generation.at(-1);
    report.update(0, summaryOf(row), fresh);
    window.evogaitLive.events++;
    window.evogaitLive.generations = data.runs[0].log.generation.length;
    if (row.generations > 0 && (shown == null || row.best_fitness > shown)) {
      note.replaceChildren(`A better individual was found (fitness ${fmt(row.best_fitness)}). `,
        h('button', { id: 'best-refresh' }, 'replay it'));
      note.querySelector('button').addEventListener('click', refresh);
      note.style.display = '';
    }
  }, state);
}

export function dashboardPage(app, boot) {
  if (boot.page === 'run') runPage(app, boot);
  else runsPage(app, boot);
}
