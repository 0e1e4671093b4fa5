// The admin page's results of one study: a row per participant × condition as they finish
// (stage, time, runs, regrets, ease of use and the answers, scoring), and once enough participants are
// complete the analysis (condition effects, figures) and the report download. Everything comes
// from GET /api/admin/studies/{id}/analysis, computed by the same library code as
// `ird analyze` (docs/analysis.md); the page asks again every few seconds while the study is
// open and the tab is visible.

import { ApiError } from '../common/api.js';
import { $, el, saveFile } from '../common/dom.js';
import { displayNumber } from '../common/format.js';

const POLL_MS = 5000;
const MEASURES = [
  ['total_seconds', 'Time (s)'],
  ['runs_total', 'Runs'],
  ['regret_nominal', 'Regret, nominal'],
  ['regret_augmented', 'Regret, IRD-augmented'],
  ['regret_risk_averse', 'Regret, risk-averse'],
  ['ease_of_use', 'Ease of use (1–7)'],
];

const num = (x) => (typeof x === 'number' ? displayNumber(x) : '–');
const pText = (p) => (p < 0.0001 ? 'p < .0001' : `p = ${p.toFixed(p < 0.001 ? 4 : 3).replace(/^0/, '')}`);

/**
 * Shows and keeps up to date the results of study `id`, through `admin` (adminApi).
 * `onError(context, error)` reports a failure; `onStages()` (optional) is called when a
 * participant's stage has changed since the last update (the page then refreshes the study's
 * participant list and progress). Returns a function that stops the updates.
 */
export function followResults(id, admin, onError, onStages = () => {}) {
  let stopped = false;
  let timer = null;
  let stages = null;  // "participant:stage ..." of the last reply

  async function update() {
    timer = null;
    if (stopped) return;
    try {
      const reply = await admin.analysis(id);
      if (!stopped) {
        render(reply);
        const now = (reply.participants ?? []).map((p) => `${p.participant}:${p.stage}`).join(' ');
        if (stages !== null && now !== stages) onStages();
        stages = now;
      }
    } catch (e) {
      if (stopped) return;
      // A study without participants is a state, not a failure: say it where the rows go.
      if (e instanceof ApiError && e.status === 409) showEmpty('No participants yet: add participant links above (Add participants).');
      else onError('Loading the results', e);
    }
    if (!stopped && !document.hidden) timer = setTimeout(update, POLL_MS);
  }
  const visible = () => {
    if (!document.hidden && !timer && !stopped) update();
  };
  document.addEventListener('visibilitychange', visible);

  const button = $('#download-report');
  const download = async () => {
    const status = $('#report-status');
    status.textContent = 'Preparing the report…';
    button.disabled = true;
    try {
      const blob = await admin.reportFile(id);
      saveFile(`analysis-${id}.html`, blob);
      status.textContent = `Downloaded analysis-${id}.html (${blob.size} bytes).`;
    } catch (e) {
      status.textContent = '';
      onError('Downloading the report', e);
    } finally {
      button.disabled = false;
    }
  };
  button.addEventListener('click', download);

  $('#results-table tbody').replaceChildren();
  $('#results-status').textContent = 'Loading the results…';
  $('#analysis').hidden = true;
  update();
  return () => {
    stopped = true;
    if (timer) clearTimeout(timer);
    document.removeEventListener('visibilitychange', visible);
    button.removeEventListener('click', download);
  };
}

// The study has no participants (the server's 409): nothing to show yet.
function showEmpty(message) {
  $('#results-table tbody').replaceChildren();
  $('#results-status').textContent = message;
  $('#analysis').hidden = true;
}

function render(reply) {
  // One row per participant × condition, in the order done.
  const rows = [];
  for (const p of reply.participants ?? []) {
    for (const [condition, m] of Object.entries(p.conditions ?? {})) {
      rows.push(el('tr', { dataset: { participant: p.participant, condition } }, [
        el('td', {}, p.participant),
        el('td', {}, p.stage),
        el('td', {}, condition),
        ...MEASURES.map(([key]) => el('td', { class: 'num', dataset: { measure: key } }, num(m[key]))),
        el('td', { class: 'answers' }, m.likert ? m.likert.join(' ') : '–'),
        el('td', {}, m.regret_state || '–'),
      ]));
    }
  }
  $('#results-table tbody').replaceChildren(...rows);
  const ready = reply.analysis !== null && reply.analysis !== undefined;
  $('#results-status').textContent = ready
    ? `${reply.complete} complete participants in the analysis.`
    : `The analysis appears once ${reply.minimum} participants are complete (both conditions submitted and scored; ${reply.complete} so far).`;
  const box = $('#analysis');
  box.hidden = !ready;
  if (!ready) return;

  // The condition effect of each measure, as the paper reports it.
  const a = reply.analysis;
  $('#effects-table tbody').replaceChildren(...MEASURES.map(([key, label]) => {
    const m = a.measures[key];
    const e = a.anova.find((x) => x.measure === key && x.effect === 'condition');
    const cell = (s) => (s.n > 0 ? `${num(s.mean)} ± ${num(s.sem)} (n ${s.n})` : 'no data');
    const effect = e?.status === 'ok'
      ? `F(${e.df1}, ${e.df2}) = ${e.F.toFixed(2)}, ${pText(e.p)}`
      : `not testable: ${e?.why ?? 'no test'}`;
    return el('tr', { class: e?.status === 'ok' && e.p < 0.05 ? 'significant' : undefined, dataset: { measure: key } }, [
      el('th', { scope: 'row' }, label),
      el('td', { class: 'num' }, cell(m.independent)),
      el('td', { class: 'num' }, cell(m.joint)),
      el('td', {}, effect),
    ]);
  }));
  // Figures as images of the server's SVG (an <img> runs no script, whatever the SVG holds).
  $('#analysis-figures').replaceChildren(...(reply.figures ?? []).map((f) => el('figure', {}, [
    el('img', { src: `data:image/svg+xml;charset=utf-8,${encodeURIComponent(f.svg)}`, alt: f.caption, dataset: { file: f.file } }),
    el('figcaption', {}, f.caption),
  ])));
}
