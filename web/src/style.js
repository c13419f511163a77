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
`;
