// The two design modes. Independent: one panel per training environment (its view, its
// sliders, Run, its run count). Joint: one slider set for all environments, whose views stand
// side by side. Slider values are stored server-side (events route), so a reload restores them.

import { el } from '../common/dom.js';
import { displayNumber, featureBounds, planStatusNote } from '../common/format.js';
import { createSliderSet } from '../common/sliders.js';
import { createHistory } from './history.js';
import { createView } from '../views/index.js';

function summary(plan) {
  const cells = plan.trajectory?.path?.length;
  const waypoints = plan.trajectory?.waypoints?.length;
  const size = cells !== undefined ? `${cells} cells` : waypoints !== undefined ? `${waypoints} waypoints` : 'planned';
  // The arm's planner also maximises a reward no slider sets (smoothness): shown after θ·φ.
  const fixed = Number.isFinite(plan.fixed_reward) && plan.fixed_reward !== 0 ? ` + fixed reward ${displayNumber(plan.fixed_reward)}` : '';
  const reward = Number.isFinite(plan.reward) ? `, reward ${displayNumber(plan.reward)} under these weights${fixed}` : '';
  const note = planStatusNote(plan);  // a plan that did not converge or is infeasible says so
  return `Path: ${size}${reward}.${note ? ` ${note}` : ''}`;
}

// What a view says before its first run in this page (paths are not kept across reloads).
const notRun = (runs) => (runs > 0 ? `${runs} run${runs === 1 ? '' : 's'} so far; Run to see the path again.` : 'Not run yet.');

// A view that shows the goal (if set) under the last run.
function goalAware(view) {
  let run = null;
  let goal = null;
  let other = null;
  const redraw = () => view.show([
    ...(goal ? [{ trajectory: goal, label: 'goal', style: 'desired' }] : []),
    ...(other ? [other] : []),
    ...(run ? [run] : []),
  ]);
  return {
    showRun(plan) {
      run = plan;
      redraw();
    },
    /** Another run's plan drawn beside the current one (null: none). */
    setCompare(plan) {
      other = plan;
      redraw();
    },
    setGoal(trajectory) {
      goal = trajectory;
      redraw();
    },
    dispose: () => view.dispose(),
  };
}

// The middle of the proxy space (a fresh session's sliders, and Reset's).
function middleOf(project) {
  return Object.fromEntries(project.features.map((f) => {
    const { lo, hi } = featureBounds(project.proxy_space, f);
    return [f, (lo + hi) / 2];
  }));
}

function viewFigure(env, caption, viewOptions, runs = 0) {
  const holder = el('div', { class: 'view' });
  const info = el('p', { class: 'plan-info', textContent: notRun(runs), attrs: { 'aria-live': 'polite' } });
  const figure = el('figure', { class: 'env-view', dataset: { environment: env.name } }, [
    caption ? el('figcaption', {}, env.name) : null, holder, info,
  ]);
  const view = goalAware(createView(holder, env.layout, viewOptions));
  return { figure, view, info };
}

/**
 * Builds both modes into `independentRoot` and `jointRoot`. `ctx`: {session, project, state,
 * api, queue(fn), onError(context, error), viewOptions}. Returns {apply(state), dispose()}
 * where `apply` resets sliders and run counts from a session state (after an import).
 */
export function createDesignPanels(independentRoot, jointRoot, ctx) {
  const { project, api } = ctx;
  const space = project.proxy_space;
  // Each slider says what it means: "cells of sand on the path, per cell; ← avoid · don't mind →".
  const featureInfo = project.feature_info ?? {};
  const describe = (f) => {
    const i = featureInfo[f];
    return i ? `${i.meaning}, ${i.unit}; ← ${i.low} · ${i.high} →` : "";
  };
  const views = [];

  // Independent: a panel per environment.
  const panels = new Map();
  independentRoot.replaceChildren();
  const grid = el('div', { class: 'panels' });
  independentRoot.appendChild(grid);
  for (const env of project.environments) {
    const h = el('h3', { textContent: env.name, id: `panel-${env.name}` });
    const panel = el('article', { class: 'panel', dataset: { environment: env.name }, attrs: { 'aria-labelledby': h.id } });
    const { figure, view, info } = viewFigure(env, false, ctx.viewOptions, ctx.state.runs?.[env.name] ?? 0);
    views.push(view);
    const sliders = createSliderSet({
      name: env.name,
      features: project.features,
      space,
      describe,
      absent: new Set(env.absent ?? []),
      values: ctx.state.proxies?.[env.name],
      onCommit: (feature, value) =>
        ctx.queue(() => api.slider(ctx.session, env.name, feature, value), `Saving ${feature} in ${env.name}`),
      onRun: async (weights) => {
        info.textContent = 'Planning…';
        try {
          const reply = await ctx.queue(() => api.run(ctx.session, env.name, weights), `Run in ${env.name}`, true);
          const plan = reply.plans.find((p) => p.environment === env.name) ?? reply.plans[0];
          view.showRun({ trajectory: plan.trajectory, label: 'your run', style: 'run' });
          info.textContent = summary(plan);
          sliders.setRuns(reply.runs);
          history.add(weights, [plan]);
        } catch {
          info.textContent = 'The run failed (see the message above).';
        }
      },
    });
    const history = createHistory({
      name: env.name,
      sliders,
      middle: middleOf(project),
      show: (plans) => {
        view.showRun({ trajectory: plans[0].trajectory, label: 'your run', style: 'run' });
        info.textContent = summary(plans[0]);
      },
      compare: (plans, label) => view.setCompare(plans ? { trajectory: plans[0].trajectory, label, style: 'compare' } : null),
    });
    sliders.setRuns(ctx.state.runs?.[env.name] ?? 0);
    panel.append(h, figure, sliders.element, history.element);
    grid.appendChild(panel);
    panels.set(env.name, { sliders, view, info });
  }

  // Joint: one slider set, every environment's view in one row.
  jointRoot.replaceChildren();
  const jointViews = new Map();
  const controls = el('div', { class: 'joint-controls' });
  const jh = el('h3', { textContent: 'One proxy for all environments' });
  const row = el('div', { class: 'joint-views' });
  row.style.setProperty('--count', String(project.environments.length));
  for (const env of project.environments) {
    const v = viewFigure(env, true, ctx.viewOptions, ctx.state.joint_runs ?? 0);
    views.push(v.view);
    row.appendChild(v.figure);
    jointViews.set(env.name, v);
  }
  const joint = createSliderSet({
    name: 'All environments',
    features: project.features,
    space,
    describe,
    values: ctx.state.joint,
    runLabel: 'Run in all environments',
    onCommit: (feature, value) => ctx.queue(() => api.slider(ctx.session, null, feature, value), `Saving ${feature} (joint)`),
    onRun: async (weights) => {
      for (const v of jointViews.values()) v.info.textContent = 'Planning…';
      try {
        const reply = await ctx.queue(() => api.run(ctx.session, null, weights), 'Run in all environments', true);
        showJoint(reply.plans);
        joint.setRuns(reply.runs);
        jointHistory.add(weights, reply.plans);
      } catch {
        for (const v of jointViews.values()) v.info.textContent = 'The run failed (see the message above).';
      }
    },
  });
  function showJoint(plans) {
    for (const plan of plans) {
      const v = jointViews.get(plan.environment);
      if (!v) continue;
      v.view.showRun({ trajectory: plan.trajectory, label: 'your run', style: 'run' });
      v.info.textContent = summary(plan);
    }
  }
  const jointHistory = createHistory({
    name: 'All environments',
    sliders: joint,
    middle: middleOf(project),
    show: showJoint,
    compare: (plans, label) => {
      const of = new Map((plans ?? []).map((p) => [p.environment, p.trajectory]));
      for (const [name, v] of jointViews) {
        v.view.setCompare(of.has(name) ? { trajectory: of.get(name), label, style: 'compare' } : null);
      }
    },
  });
  joint.setRuns(ctx.state.joint_runs ?? 0);
  controls.append(jh, joint.element, jointHistory.element);
  jointRoot.append(controls, row);

  return {
    apply(state) {
      for (const [name, p] of panels) {
        p.sliders.setValues(state.proxies?.[name]);
        p.sliders.setRuns(state.runs?.[name] ?? 0);
      }
      joint.setValues(state.joint);
      joint.setRuns(state.joint_runs ?? 0);
    },
    /** Draws the goal's plans ([{environment, trajectory}], or null to hide) in every view. */
    setGoal(plans) {
      const of = new Map((plans ?? []).map((p) => [p.environment, p.trajectory]));
      for (const [name, p] of panels) p.view.setGoal(of.get(name) ?? null);
      for (const [name, v] of jointViews) v.view.setGoal(of.get(name) ?? null);
    },
    dispose() {
      for (const v of views) v.dispose();
    },
  };
}
