// Combine: starts inference on the session's proxies (independent, or augmented joint), shows
// the job's progress, then the posterior (per feature a marginal histogram, mean ± sd) and the
// posterior-mean and risk-averse plans in the project's held-out environments.

import { el } from '../common/dom.js';
import { displayNumber, featureBounds, planCountsNote, planStatusNote } from '../common/format.js';
import { createView } from '../views/index.js';

// An SVG element with attributes, appended to `parent` when given.
function svgEl(name, attrs, parent) {
  const node = el(`svg:${name}`, attrs);
  if (parent) parent.appendChild(node);
  return node;
}

/**
 * A marginal's histogram as SVG: bars over the bin edges with a count axis, the mean ± sd
 * marked, and the designer's own proxies for this feature (`proxies`: numbers) as triangles
 * under the axis.
 */
export function histogramSvg({ feature, mean, sd, histogram }, proxies = []) {
  const { edges, counts } = histogram;
  const W = 240;
  const H = 104;
  const pad = { l: 30, r: 6, t: 6, b: 28 };
  const lo = edges[0];
  const hi = edges[edges.length - 1];
  const x = (v) => pad.l + ((v - lo) / (hi - lo || 1)) * (W - pad.l - pad.r);
  const maxCount = Math.max(1, ...counts);
  const y = (c) => H - pad.b - (c / maxCount) * (H - pad.t - pad.b);
  const svg = svgEl('svg', { viewBox: `0 0 ${W} ${H}`, role: 'img', class: 'histogram', 'data-bins': counts.length });
  const title = svgEl('title', {}, svg);
  const yours = proxies.length ? `; your ${proxies.length === 1 ? 'proxy' : 'proxies'} at ${proxies.map((v) => displayNumber(v)).join(', ')}` : '';
  title.textContent = `${feature}: posterior marginal, mean ${displayNumber(mean)}, sd ${displayNumber(sd)}, ${counts.length} bins from ${displayNumber(lo)} to ${displayNumber(hi)}, at most ${maxCount} draws in a bin${yours}`;
  svg.setAttribute('aria-label', title.textContent);
  const bars = svgEl('g', { class: 'bars' }, svg);
  counts.forEach((c, i) => {
    const x0 = x(edges[i]);
    const x1 = x(edges[i + 1]);
    svgEl('rect', { x: x0 + 0.5, y: y(c), width: Math.max(0.5, x1 - x0 - 1), height: H - pad.b - y(c), class: 'bar', 'data-count': c }, bars);
  });
  // The mean ± sd as a band and a line.
  svgEl('rect', { x: x(Math.max(lo, mean - sd)), y: pad.t, width: Math.max(0, x(Math.min(hi, mean + sd)) - x(Math.max(lo, mean - sd))), height: H - pad.t - pad.b, class: 'sd-band' }, svg);
  svgEl('line', { x1: x(mean), x2: x(mean), y1: pad.t, y2: H - pad.b, class: 'mean-line' }, svg);
  // Axes: x along the bottom, y (draws per bin) on the left with 0 and the largest count.
  svgEl('line', { x1: pad.l, x2: W - pad.r, y1: H - pad.b, y2: H - pad.b, class: 'axis' }, svg);
  svgEl('line', { x1: pad.l, x2: pad.l, y1: pad.t, y2: H - pad.b, class: 'axis y-axis' }, svg);
  const text = (attrs, content) => {
    const t = svgEl('text', attrs, svg);
    t.textContent = content;
    return t;
  };
  text({ x: pad.l - 3, y: H - pad.b, 'text-anchor': 'end', 'dominant-baseline': 'central', class: 'tick y-tick' }, '0');
  text({ x: pad.l - 3, y: pad.t + 3, 'text-anchor': 'end', 'dominant-baseline': 'central', class: 'tick y-tick' }, String(maxCount));
  text({ x: 8, y: (pad.t + H - pad.b) / 2, 'text-anchor': 'middle', transform: `rotate(-90 8 ${(pad.t + H - pad.b) / 2})`, class: 'tick axis-label' }, 'draws');
  text({ x: x(lo), y: H - 4, 'text-anchor': 'start', class: 'tick' }, displayNumber(lo, 2));
  text({ x: x(hi), y: H - 4, 'text-anchor': 'end', class: 'tick' }, displayNumber(hi, 2));
  // The designer's proxies: triangles just under the x axis.
  const marks = svgEl('g', { class: 'proxies' }, svg);
  for (const v of proxies) {
    const px = x(Math.min(hi, Math.max(lo, v)));
    const top = H - pad.b + 2;
    svgEl('path', { d: `M ${px} ${top} l -4 7 h 8 z`, class: 'proxy-mark', 'data-value': v }, marks);
  }
  return svg;
}

/** What a histogram's marks mean (one legend for all of them). */
function histogramLegend() {
  const sw = (cls) => el('span', { class: `swatch ${cls}`, attrs: { 'aria-hidden': 'true' } });
  return el('ul', { class: 'legend histogram-legend' }, [
    el('li', {}, [sw('bar'), 'posterior draws per bin (height: count)']),
    el('li', {}, [sw('mean'), 'posterior mean']),
    el('li', {}, [sw('band'), 'mean ± sd']),
    el('li', {}, [sw('proxy'), 'your proxies']),
  ]);
}

/** Marginals computed from an ird.posterior document's draws (for an imported posterior). */
export function marginalsFromPosterior(doc, space, bins = 20) {
  return doc.features.map((feature, j) => {
    const values = doc.draws.map((d) => d[j]);
    const n = values.length || 1;
    const mean = doc.mean?.[feature] ?? values.reduce((a, b) => a + b, 0) / n;
    const sd = doc.sd?.[feature] ?? Math.sqrt(values.reduce((a, b) => a + (b - mean) ** 2, 0) / Math.max(1, n - 1));
    const { lo, hi } = featureBounds(space, feature);
    const edges = Array.from({ length: bins + 1 }, (_, i) => lo + ((hi - lo) * i) / bins);
    const counts = new Array(bins).fill(0);
    for (const v of values) {
      const i = Math.min(bins - 1, Math.max(0, Math.floor(((v - lo) / (hi - lo)) * bins)));
      counts[i]++;
    }
    return { feature, mean, sd, histogram: { edges, counts } };
  });
}

/**
 * Shows `marginals` in `root` (emptied): one figure per feature. `proxies` (optional): the
 * designer's proxies, [{feature: value}], marked on each histogram.
 */
export function renderPosterior(root, marginals, { heading, status, proxies = [] } = {}) {
  root.replaceChildren(
    el('h3', {}, heading ?? 'Posterior'),
    status ? el('p', { class: 'posterior-status', textContent: status }) : '',
    el('div', { class: 'marginals' }, marginals.map((m) => el('figure', { class: 'marginal', dataset: { feature: m.feature } }, [
      el('figcaption', {}, [el('strong', {}, m.feature), ' ', el('span', { class: 'mean-sd' }, `${displayNumber(m.mean)} ± ${displayNumber(m.sd)}`)]),
      histogramSvg(m, proxies.map((w) => w?.[m.feature]).filter(Number.isFinite)),
    ]))),
    histogramLegend(),
  );
}

/** Shows the previews of a Combine result in `root` (emptied); returns the views made. */
export function renderPreviews(root, previews, viewOptions) {
  root.replaceChildren();
  const views = [];
  if (!previews?.length) return views;
  const row = el('div', { class: 'previews' });
  for (const p of previews) {
    const holder = el('div', { class: 'view' });
    const notes = [['posterior mean', p.mean], ['risk-averse', p.risk_averse]]
      .map(([label, plan]) => (planStatusNote(plan) ? `${label}: ${planStatusNote(plan)}` : ''))
      .filter(Boolean);
    row.appendChild(el('figure', { class: 'env-view preview', dataset: { environment: p.environment } }, [
      el('figcaption', {}, p.environment), holder,
      ...(notes.length ? [el('p', { class: 'plan-info plan-warning' }, notes.join(' '))] : []),
    ]));
    const view = createView(holder, p.layout, viewOptions);
    view.show([
      { trajectory: p.mean.trajectory, label: 'posterior mean', style: 'mean' },
      { trajectory: p.risk_averse.trajectory, label: 'risk-averse', style: 'risk_averse' },
    ]);
    views.push(view);
  }
  const h = el('h3', {}, 'Plans in held-out environments');
  const note = el('p', { class: 'hint' }, 'Planned with the posterior mean and with the risk-averse reward (worst case over the posterior draws).');
  root.append(h, note, row);
  return views;
}

// The planner's record of a Combine (docs/studio.md): its proxy tables and previews.
function planStatusText(planStatus) {
  if (!planStatus) return '';
  const tables = Object.entries(planStatus.proxy_tables ?? {})
    .map(([env, counts]) => planCountsNote(counts, `in the proxy table of ${env}`))
    .filter(Boolean);
  return [...tables, planCountsNote(planStatus.previews, 'in the previews')].filter(Boolean).join(' ');
}

function summaryText(posterior) {
  const s = posterior?.summary;
  if (!s) return '';
  const status = s.status === 'ok' ? 'converged' : `${s.status.replace('_', ' ')}${s.message ? `: ${s.message}` : ''}`;
  const draws = posterior.draw_count ?? posterior.draws?.length;
  return `${posterior.mode === 'joint' ? 'Augmented joint' : 'Independent'} posterior${draws ? `, ${draws} draws` : ''} (${status}).`;
}

/**
 * Wires the Combine controls. `els`: {button, methodInputs, progress, progressText,
 * progressBox, posterior, previews}; `ctx`: {session, project, api, onError, viewOptions,
 * onDone(result)}. Returns {dispose()}.
 */
export function createCombine(els, ctx) {
  let views = [];
  let timer = null;
  let disposed = false;
  // Every posterior of this page, newest first: a Combine never replaces the last one without
  // keeping it, and any of them can be shown again.
  const kept = [];
  const picker = el('select', { id: 'posterior-history', attrs: { 'aria-label': 'Posterior to show' } });
  const pickerRow = el('p', { class: 'posterior-history', hidden: true }, [el('label', { htmlFor: 'posterior-history' }, 'Posterior: '), picker]);
  els.posterior.before(pickerRow);
  function showKept(i) {
    const k = kept[i];
    for (const v of views) v.dispose();
    views = [];
    renderPosterior(els.posterior, k.marginals, { heading: k.heading, status: k.status, proxies: k.proxies });
    if (k.previews) views = renderPreviews(els.previews, k.previews, ctx.viewOptions);
    else els.previews.replaceChildren();
  }
  function keep(entry) {
    kept.unshift(entry);
    picker.replaceChildren(...kept.map((k, i) => el('option', { value: String(i), textContent: `${k.title}${i === 0 ? ' (latest)' : ''}` })));
    picker.value = '0';
    pickerRow.hidden = kept.length < 2;
    showKept(0);
  }
  picker.addEventListener('change', () => showKept(Number(picker.value)));
  let number = 0;
  const mode = () => els.methodInputs.find((i) => i.checked)?.value ?? 'independent';

  const setProgress = (p, stage) => {
    els.progress.value = p;
    els.progressText.textContent = `${Math.round(p * 100)} %${stage ? ` (${stage})` : ''}`;
  };

  // Long-polls the job: the server answers as soon as it is done (or after a second, with its
  // progress), so the result is shown without a polling interval's delay.
  async function poll(job) {
    const wait = (ms) => new Promise((r) => { timer = setTimeout(r, ms); });
    for (;;) {
      if (disposed) return null;
      const asked = performance.now();
      const s = await ctx.api.job(job, 1);
      if (s.state === 'done') return s.result;
      if (s.state === 'failed') throw new Error(s.error ?? 'the job failed');
      setProgress(Number(s.progress) || 0, typeof s.stage === 'string' ? s.stage : '');
      if (performance.now() - asked < 200) await wait(200); // a server that did not wait
    }
  }

  async function combine() {
    els.button.disabled = true;
    els.progressBox.hidden = false;
    els.progressBox.dataset.state = 'running';
    setProgress(0);
    try {
      await ctx.flush?.(); // the proxies as last set, not as the server had them a moment ago
      const usedMode = mode();
      const { job } = await ctx.api.combine(ctx.session, usedMode);
      const result = await poll(job);
      if (!result) return;
      setProgress(1);
      els.progressBox.dataset.state = 'done';
      // The proxies this Combine used, marked on the histograms.
      const state = await ctx.api.session(ctx.session).catch(() => null);
      const proxies = !state ? [] : usedMode === 'joint' ? [state.joint] : Object.values(state.proxies ?? {});
      keep({
        title: `Combine ${++number}, ${usedMode === 'joint' ? 'augmented joint' : 'independent'}, ${new Date().toLocaleTimeString()}`,
        marginals: result.marginals,
        previews: result.previews,
        status: [summaryText(result.posterior), planStatusText(result.plan_status)].filter(Boolean).join(' '),
        proxies,
      });
      ctx.onDone?.(result);
    } catch (e) {
      els.progressBox.dataset.state = 'failed';
      ctx.onError('Combine', e);
    } finally {
      els.button.disabled = false;
    }
  }

  const onClick = () => combine();
  els.button.addEventListener('click', onClick);
  return {
    showImported(doc) {
      keep({
        title: 'imported posterior',
        heading: 'Posterior (imported)',
        marginals: marginalsFromPosterior(doc, ctx.project.proxy_space),
        previews: null,
        status: summaryText(doc),
        proxies: [],
      });
    },
    dispose() {
      disposed = true;
      pickerRow.remove();
      clearTimeout(timer);
      els.button.removeEventListener('click', onClick);
      for (const v of views) v.dispose();
    },
  };
}
