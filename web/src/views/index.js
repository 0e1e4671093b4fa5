// One entry point for every environment view: createView(container, layout) → {show(plans),
// dispose()}, dispatching on the layout's kind: grid (grid_view.js, SVG) or arm (arm_view.js,
// three.js). The arm module and three.js are loaded on first use, so grid pages never fetch them.
// `plans` is [{trajectory, label, style}] (style: run, desired, mean, risk_averse).

import { el } from '../common/dom.js';
import { createGridView } from './grid_view.js';

/** "grid" or "arm": `layout.kind` when given, else read from the layout's fields. */
export function layoutKind(layout) {
  if (layout && typeof layout.kind === 'string') return layout.kind;
  if (layout && Array.isArray(layout.rows)) return 'grid';
  if (layout && (layout.table || layout.person || layout.vase)) return 'arm';
  throw new Error('view: the layout is neither a grid (rows) nor an arm scene (table, vase, person)');
}

// The arm module (and three.js), fetched and evaluated once.
let armModule = null;
const loadArm = () => (armModule ??= import('./arm_view.js'));

/**
 * Fetches the view module of `kind` ahead of its first use and compiles its shaders (the page
 * calls it when idle if a project of that kind is listed), so opening such a project waits for
 * neither. Resolves when done; then <html> has data-views-preloaded="KIND" (tests wait on it).
 */
export function preloadView(kind) {
  if (kind !== 'arm') return Promise.resolve();
  // The module, then its shader programs compiled (warmUp); a failure is shown when a view is made.
  return loadArm()
    .then((module) => module.warmUp?.())
    .then(() => { document.documentElement.dataset.viewsPreloaded = kind; })
    .catch(() => {});
}

// The arm view behind a synchronous face: plans given before the module loads are shown once it
// has. `ready` resolves when the real view exists (tests and screenshots wait on it).
function createLazyArmView(container, layout, options) {
  let view = null;
  let pending = null;
  let disposed = false;
  const ready = loadArm()
    .then((module) => {
      if (disposed) return;
      const factory = module.createArmView ?? module.createView ?? module.default;
      view = factory(container, layout, options);
      if (pending) view.show(pending);
    })
    .catch((e) => {
      container.replaceChildren(el('p', { class: 'view-error' }, `The 3-D view could not be shown: ${e.message}`));
    });
  return {
    ready,
    show(plans) {
      if (view) view.show(plans);
      else pending = plans;
    },
    dispose() {
      disposed = true;
      if (view) view.dispose();
      container.replaceChildren();
    },
  };
}

/**
 * A view of one environment in `container`. `layout` is the environment's JSON (as in the API);
 * `options` (optional) may hold `terrains` ([{name, letter}]) for grid legends.
 */
export function createView(container, layout, options = {}) {
  const kind = layoutKind(layout);
  if (kind === 'grid') {
    const view = createGridView(container, layout, options);
    return { ...view, ready: Promise.resolve() };
  }
  if (kind === 'arm') return createLazyArmView(container, layout, options);
  throw new Error(`view: unknown layout kind "${kind}"`);
}
