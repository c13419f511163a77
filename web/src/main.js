// The viewer's entry: a report file inlines its data (<script id="evogait-data">); a page of
// `evogait dashboard` says which page it is (<script id="evogait-dashboard">) and fetches the
// rest from the dashboard.
import { CSS } from './style.js';
import { renderReport } from './report.js';
import { dashboardPage } from './dashboard.js';

function main() {
  const style = document.createElement('style');
  style.textContent = CSS;
  document.head.appendChild(style);
  const app = document.getElementById('app');
  const inlined = document.getElementById('evogait-data');
  if (inlined) {
    const data = JSON.parse(inlined.textContent);
    performance.mark('evogait-parsed');
    renderReport(app, data);
    return;
  }
  dashboardPage(app, JSON.parse(document.getElementById('evogait-dashboard').textContent));
}

main();
