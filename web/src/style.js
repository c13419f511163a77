export const CSS = `
body { font: 14px/1.4 system-ui, sans-serif; margin: 0; color: #1d2733; background: #fafbfc; }
header { background: #1d2733; color: #fff; padding: 12px 20px; }
header h1 { font-size: 20px; margin: 0; }
header .gen { opacity: 0.7; font-size: 12px; }
main { padding: 8px 20px 40px; max-width: 1240px; }
section { margin-top: 18px; }
h2 { font-size: 17px; border-bottom: 1px solid #d5dbe2; padding-bottom: 4px; }
table.kv, table.sweep { border-collapse: collapse; font-size: 13px; margin: 6px 0; }
table.kv td, table.kv th, table.sweep td, table.sweep th { border: 1px solid #d5dbe2; padding: 3px 8px; text-align: left; }
table.kv th { background: #eef2f6; font-weight: 600; }
pre { background: #f0f3f6; padding: 8px; font-size: 12px; overflow: auto; max-height: 320px; }
.charts { display: flex; flex-wrap: wrap; gap: 10px; }
svg.chart { max-width: 100%; background: #fff; border: 1px solid #d5dbe2; }
svg.chart text { font-size: 11px; fill: #334; }
svg.chart .chart-title { font-size: 13px; font-weight: 600; }
svg.chart .grid { stroke: #e4e8ee; }
svg.chart .frame { fill: none; stroke: #99a3ad; }
svg.chart .cursor { stroke: #d62728; stroke-width: 1; stroke-dasharray: 3 3; }
.toggle button, .controls button { margin-right: 4px; }
.toggle button.on { font-weight: 700; }
.replay { display: inline-block; border: 1px solid #d5dbe2; background: #fff; padding: 6px; }
.controls { display: flex; align-items: center; gap: 10px; margin-top: 6px; }
.controls input[type=range] { width: 320px; }
.controls .time { font-variant-numeric: tabular-nums; min-width: 110px; }
.warn { color: #a33; }
.replay-canvas { position: relative; }
.replay-canvas canvas { display: block; }
.replay-overlay { position: absolute; top: 8px; left: 8px; padding: 5px 9px; border-radius: 4px; background: rgba(18, 26, 36, 0.62); color: #f2f5f8; font: 12px/1.45 ui-monospace, SFMono-Regular, Menlo, Consolas, monospace; font-variant-numeric: tabular-nums; pointer-events: none; white-space: pre; }
.replay-overlay .replay-overlay-label { font-weight: 700; max-width: 420px; overflow: hidden; text-overflow: ellipsis; }
.replay-overlay .fallen { color: #ff5c5c; font-weight: 700; }
.chart-box { position: relative; display: inline-block; vertical-align: top; max-width: 100%; }
.chart-tools { display: flex; align-items: center; gap: 4px; margin-bottom: 2px; font-size: 11px; color: #556; }
.chart-tools button { font-size: 11px; padding: 1px 6px; }
.chart-tools button.on { background: #1d2733; color: #fff; }
.chart-tools input[type=range] { width: 80px; margin: 0 0 0 6px; }
.chart-tools .chart-smooth-val { min-width: 28px; font-variant-numeric: tabular-nums; }
.chart-tip { position: absolute; z-index: 2; pointer-events: none; white-space: nowrap; background: rgba(255, 255, 255, 0.95); border: 1px solid #99a3ad; border-radius: 3px; padding: 3px 6px; font-size: 11px; font-variant-numeric: tabular-nums; box-shadow: 0 1px 4px rgba(0, 0, 0, 0.15); }
.chart-tip .chart-tip-x { font-weight: 600; }
.chart-tip i { display: inline-block; width: 10px; height: 3px; margin-right: 5px; vertical-align: middle; }
svg.chart .chart-hit { cursor: crosshair; }
svg.chart .chart-sel { fill: rgba(31, 119, 180, 0.12); stroke: #1f77b4; stroke-width: 1; pointer-events: none; }
svg.chart .chart-xhair { stroke: #778; stroke-width: 1; pointer-events: none; }
svg.chart .legend-item { cursor: pointer; }
svg.chart .legend-item.off { opacity: 0.3; }
header .live { font-size: 12px; margin-left: 0; }
header .live::before { content: '\\25cf  '; }
header .live.on::before { color: #4ade80; }
header .live.off::before { color: #f87171; }
header a.back { color: #cfe3ff; font-size: 12px; text-decoration: none; }
.note { background: #fff7db; border: 1px solid #e8d48a; padding: 6px 10px; }
table.runs tr.status-running td { background: #f1faf3; }
table.runs a { color: #1f5fa8; }
.compare { margin-top: 8px; }
`;
