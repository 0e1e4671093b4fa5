// Number formatting shared by the designer's widgets.

/** A number for an input field or a label: at most 4 decimals, no trailing zeros, ASCII minus. */
export function formatNumber(x) {
  if (!Number.isFinite(x)) return String(x);
  const s = Number(x.toFixed(4)).toString();
  return s === '-0' ? '0' : s;
}

/** A number for reading: like formatNumber with a typographic minus sign. */
export function displayNumber(x, decimals = 3) {
  if (!Number.isFinite(x)) return String(x);
  const s = Number(x.toFixed(decimals)).toString();
  return s === '-0' ? '0' : s.replace('-', '\u2212');
}

/**
 * A feature's bounds {lo, hi} in a project's proxy space, whose `lo` and `hi` are either numbers
 * (one box side for all features) or objects keyed by feature name.
 */
export function featureBounds(space, feature) {
  const pick = (v) => (typeof v === 'number' ? v : v?.[feature]);
  return { lo: pick(space.lo), hi: pick(space.hi) };
}

/**
 * What a person should know about how a plan went (its `status` and `message`, docs/studio.md),
 * or '' when the planner converged: "Not converged: ..." or "Infeasible: ...".
 */
export function planStatusNote(plan) {
  const s = plan?.status;
  if (!s || s === 'optimal' || s === 'locally_optimal') return '';
  const name = s === 'not_converged' ? 'Not converged' : s === 'infeasible' ? 'Infeasible' : s;
  return `${name}${plan.message ? `: ${plan.message}` : ''}.`;
}

/**
 * A sentence on plan counts {optimal, locally_optimal, not_converged, infeasible} of `what`, or
 * '' when every plan converged: "2 of 30 plans in the proxy tables did not converge, 1 is infeasible."
 */
export function planCountsNote(counts, what) {
  if (!counts) return '';
  const bad = (counts.not_converged ?? 0) + (counts.infeasible ?? 0);
  if (!bad) return '';
  const total = (counts.optimal ?? 0) + (counts.locally_optimal ?? 0) + bad;
  const parts = [];
  if (counts.not_converged) parts.push(`${counts.not_converged} did not converge`);
  if (counts.infeasible) parts.push(`${counts.infeasible} ${counts.infeasible === 1 ? 'is' : 'are'} infeasible`);
  return `${bad} of ${total} plans ${what}: ${parts.join(', ')}.`;
}
