// The optimizer's own state over the generations, one panel per family, from the counters each
// optimizer records (log.stats): what an evolutionary-computation user looks at first when a
// run stalls.
//   CMA-ES (cmaes, sep-cmaes): pycma's plot(): step size sigma with the axis ratio, the
//     principal axis lengths sqrt(eig(C)), and the standard deviation of every coordinate.
//   GA family (ga, micro-ga, musga, micro-ais, directed-ga): diversity and restarts; the
//     population's mean and best as the engine sees them; directed-ga's candidates rejected by
//     the sigma threshold before a trial (seed 003), i.e. trials saved; musga's per-segment
//     bests (seed 000, section 4).
import { lineChart, PALETTE } from './charts.js';

const byPrefix = (stats, prefix) => Object.keys(stats).filter((k) => k.startsWith(prefix)).sort();

// Charts as [{id, title, yLabel, keys, names?, logY}] for the counters this run has.
function panelsOf(stats) {
  const has = (k) => Array.isArray(stats[k]);
  const out = [];
  if (has('sigma')) {
    const keys = ['sigma', has('axis_ratio') ? 'axis_ratio' : null].filter(Boolean);
    out.push({ id: 'sigma', title: 'step size σ and axis ratio', yLabel: 'σ, axis ratio', keys,
      names: { sigma: 'σ', axis_ratio: 'axis ratio' }, logY: true });
    const axes = byPrefix(stats, 'axis_length_');
    if (axes.length) {
      out.push({ id: 'axes', title: 'principal axis lengths √eig(C)', yLabel: 'length', keys: axes,
        logY: true, names: Object.fromEntries(axes.map((k) => [k, `axis ${Number(k.slice(12))}`])) });
    }
    const sds = byPrefix(stats, 'sd_');
    if (sds.length) {
      out.push({ id: 'stds', title: 'standard deviation of each coordinate σ√C_jj', logY: true,
        yLabel: 'sd (space units)', keys: sds,
        names: Object.fromEntries(sds.map((k) => [k, k.slice(3)])) });
    }
    const sizes = ['lambda', 'mu', 'restarts'].filter(has);
    if (has('restarts') && stats.restarts.some((v) => v > 0)) {
      out.push({ id: 'lambda', title: 'population size and restarts (IPOP/BIPOP)',
        yLabel: 'count', keys: sizes, names: { lambda: 'λ', mu: 'μ' } });
    }
  }
  if (has('diversity')) {
    out.push({ id: 'diversity', title: 'diversity', yLabel: 'share', keys: ['diversity'] });
  }
  const restarts = ['restarts', 'reinitializations'].filter(has);
  if (!has('sigma') && restarts.length) {
    out.push({ id: 'restarts', title: 'restarts (nominal convergence)', yLabel: 'count',
      keys: restarts });
  }
  if (has('mean_fitness') && has('max_fitness')) {
    out.push({ id: 'population', title: 'population kept (elitism): best and mean',
      yLabel: 'fitness', keys: ['max_fitness', 'mean_fitness'],
      names: { max_fitness: 'best kept', mean_fitness: 'mean kept' } });
  }
  if (has('rejected_total')) {
    out.push({ id: 'rejected', title: 'candidates rejected before a trial (trials saved)',
      yLabel: 'candidates', keys: ['rejected_total', 'rejected', 'forced', 'safe_replaced']
        .filter(has),
      names: { rejected_total: 'trials saved (total)', rejected: 'rejected this generation',
        forced: 'forced', safe_replaced: 'clamped to the safe region' } });
  }
  // Robustness at a lower price: a curriculum's width of the randomized ranges, and UH-CMA-ES's
  // rank-change measure (above 0: noise dominates the ranking, sigma is raised).
  if (has('curriculum_width')) {
    out.push({ id: 'curriculum', title: 'curriculum: width of the randomized ranges',
      yLabel: 'share of the full ranges', keys: ['curriculum_width'] });
  }
  if (has('noise_s')) {
    out.push({ id: 'noise', title: 'uncertainty handling: rank-change measure s̄ (> 0: noise)',
      yLabel: 's̄', keys: ['noise_s'] });
  }
  const segments = byPrefix(stats, 'segment_best_');
  if (segments.length) {
    out.push({ id: 'segments', title: 'best score of each segment (μsGA archive)',
      yLabel: 'segment score', keys: segments,
      names: Object.fromEntries(segments.map((k) => [k, `segment ${Number(k.slice(13))}`])) });
  }
  return out;
}

// The panels of run `index` against the log's x column `xKey`: {el, update()} (update redraws
// from the log as it is now, keeping each chart's zoom).
export function optimizerPanels(run, index, xKey, xLabel) {
  const box = document.createElement('div');
  box.className = 'charts';
  const charts = [];
  const build = () => {
    const L = run.log, stats = L.stats ?? {};
    return panelsOf(stats).map((p) => ({
      ...p,
      series: p.keys.map((k, i) => ({
        name: p.keys.length > 1 ? p.names?.[k] ?? k : '', x: L[xKey], y: stats[k],
        color: PALETTE[i % PALETTE.length], width: 1.4,
        source: `runs/${index}/log/stats/${k}`,
      })),
    }));
  };
  const draw = () => {
    box.replaceChildren();
    charts.length = 0;
    for (const p of build()) {
      const c = lineChart({ title: `${run.name}: ${p.title}`, xLabel, yLabel: p.yLabel,
        series: p.series, logY: p.logY, id: `${p.id}-${index}` });
      charts.push({ id: p.id, chart: c, keys: p.keys.join() });
      box.append(c.el);
    }
  };
  draw();
  return {
    el: box,
    empty: charts.length === 0,
    update() {
      const next = build();
      // New counters (a restart, a first generation): drawn again; otherwise grown in place.
      if (next.length !== charts.length || next.some((p, i) => p.keys.join() !== charts[i].keys)) {
        draw();
        return;
      }
      next.forEach((p, i) => charts[i].chart.setData({ series: p.series }, { keepView: true }));
    },
  };
}
