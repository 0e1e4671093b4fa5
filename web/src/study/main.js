// A participant's study (/study/<token>): instructions; per condition (independent: one slider
// set per environment; joint: one set for all) the desired trajectory in each environment, Run
// to see the planner's trajectory over it, Submit; then the other condition; then Q1–Q6 on a
// 7-point scale per condition; a thank-you page. The server keeps the stage: reloading the page
// resumes where the participant was. API: docs/studio.md "Participant".

import { ApiError, studyApi } from '../common/api.js';
import { $, el, errorBanner } from '../common/dom.js';
import { createSliderSet } from '../common/sliders.js';
import { createView, preloadView } from '../views/index.js';
import { createEventQueue } from './events.js';
import { renderQuestionnaire } from './questionnaire.js';


// The participant's token: the last segment of /study/<token> (or ?p=<token> when opened as a file).
const token = decodeURIComponent(
  window.location.pathname.replace(/\/+$/, '').split('/').pop() === 'study.html'
    ? new URLSearchParams(window.location.search).get('p') ?? ''
    : window.location.pathname.replace(/\/+$/, '').split('/').pop() ?? '',
);
const study = studyApi(token);

export const CONDITION_TITLES = { independent: 'Independent design', joint: 'Joint design' };
const conditionTitle = (c) => CONDITION_TITLES[c] ?? c;

// ---- Errors ---------------------------------------------------------------------------------

const banner = errorBanner();
function showError(context, error) {
  let text;
  if (error instanceof ApiError && error.status === 404) text = `${context} failed: this study link is not valid (${error.message}). Check the link you were given.`;
  if (error instanceof ApiError && error.status === 409) text = `${context} failed: ${error.message}. The page now shows where your study stands.`;
  banner.show(context, error, text);
}
const clearError = banner.clear;

// ---- Stage rendering ------------------------------------------------------------------------

const stage = $('#stage');
let views = []; // the current condition's views (disposed on every re-render)
let events = null; // the current condition's slider event queue

function disposeViews() {
  for (const v of views) v.dispose();
  views = [];
}

function card(titleText, ...children) {
  return el('section', { class: 'card' }, [el('h2', { textContent: titleText, tabIndex: -1 }), ...children]);
}

function para(text, className = '') {
  return el('p', { textContent: text, class: className || null });
}

// The study's view module (three.js for an arm study) loaded and its shaders compiled while the
// participant reads the first pages, so the environments draw at once (docs/studio.md).
let preloaded = false;
function preloadViews(kind) {
  if (preloaded || !kind) return;
  preloaded = true;
  const idle = window.requestIdleCallback ?? ((f) => setTimeout(f, 200));
  idle(() => preloadView(kind));
}

function render(state) {
  preloadViews(state.project?.kind);
  disposeViews();
  events = null;
  stage.dataset.stage = state.stage;
  const conditions = state.conditions ?? [];
  const index = conditions.indexOf(state.current);
  const note = $('#progress-note');
  if (state.stage === 'condition' && index >= 0) note.textContent = `Part ${index + 1} of ${conditions.length}: ${conditionTitle(state.current)}`;
  else if (state.stage === 'questionnaire') note.textContent = 'Last step: a short questionnaire';
  else note.textContent = '';

  if (state.stage === 'instructions') renderInstructions(state);
  else if (state.stage === 'condition') renderCondition(state);
  else if (state.stage === 'questionnaire') renderQuestions(state);
  else if (state.stage === 'done') renderDone();
  else stage.replaceChildren(card('Study', para(`Unknown stage "${state.stage}".`)));
  stage.querySelector('h2')?.focus();
}

async function load() {
  try {
    render(await study.state());
  } catch (e) {
    stage.replaceChildren(card('Study', para('The study could not be loaded.')));
    showError('Loading the study', e);
  }
}

// A call that changes the stage (`action()` resolves to the new state): on 409 (wrong stage)
// the page reloads the state.
async function advance(context, action, button) {
  if (button) button.disabled = true;
  try {
    const state = await action();
    clearError();
    render(state);
  } catch (e) {
    showError(context, e);
    if (e instanceof ApiError && e.status === 409) await load();
  } finally {
    if (button) button.disabled = false;
  }
}

// ---- Instructions ---------------------------------------------------------------------------

function renderInstructions(state) {
  const conditions = state.conditions ?? [];
  const list = el('ol', {}, conditions.map((c) => el('li', {}, c === 'joint'
    ? `${conditionTitle(c)}: one set of sliders applies to every environment at once.`
    : `${conditionTitle(c)}: each environment has its own set of sliders.`)));
  const features = state.project?.features ?? [];
  const start = el('button', { type: 'button', class: 'primary', id: 'start', textContent: 'Start the study' });
  // A study's consent text: the participant agrees before starting.
  let consent = null;
  if (state.consent) {
    const box = el('input', { type: 'checkbox', id: 'consent-given' });
    consent = el('div', { class: 'consent', id: 'consent' }, [
      ...paragraphs(state.consent),
      el('label', {}, [box, ' I have read this and agree to take part.']),
    ]);
    start.disabled = true;
    box.addEventListener('change', () => { start.disabled = !box.checked; });
  }
  start.addEventListener('click', () => advance('Starting the study', () => study.start(Boolean(state.consent)), start));
  const own = state.instructions ? paragraphs(state.instructions) : [
    para('A robot plans its behaviour from a reward: a weighted sum of features'
      + (features.length ? ` (${features.join(', ')})` : '') + '. Your job is to set the weights so that the'
      + ' robot does what is shown as the desired trajectory in every environment.'),
    para('Move the sliders (or type a number), press Run to see what the robot does with those weights,'
      + ' and adjust until you are satisfied. Then press Submit. You will do this twice, in two ways:'),
  ];
  stage.replaceChildren(card('Instructions',
    ...own,
    list,
    para('Afterwards you answer six short questions about each way. There is no time limit; we record the'
      + ' time you take, your runs and your slider changes.'),
    para('Keyboard: Tab moves between controls; arrow keys move a slider; Enter on a slider runs.', 'hint'),
    consent,
    start));
}

// A text with blank lines between paragraphs, as paragraphs.
function paragraphs(text) {
  return text.split(/\n\s*\n/).map((t) => para(t.trim())).filter((p) => p.textContent);
}

// ---- A condition ----------------------------------------------------------------------------

const desiredOf = (state, env) => (state.desired ?? []).find((d) => d.environment === env)?.trajectory ?? null;

// The stored proxy of an environment (independent) or the joint one, if the state has it.
function storedProxy(state, env) {
  const p = state.proxies;
  if (env === null) return state.proxy ?? state.joint ?? p?.joint ?? p?.[''] ?? null;
  return p?.[env] ?? null;
}
function storedRuns(state, env) {
  const r = state.runs;
  if (typeof r === 'number') return r;
  if (env === null) return r?.joint ?? r?.[''] ?? state.joint_runs ?? 0;
  return r?.[env] ?? 0;
}

// One environment's figure: a view showing the desired trajectory and, after a run, the run.
function environmentFigure(env, layout, desired) {
  const box = el('div', { class: 'view-box' });
  const info = el('p', { class: 'plan-info', attrs: { 'aria-live': 'polite' } });
  const figure = el('figure', { class: 'env-view study-view', dataset: { environment: env } }, [
    el('figcaption', {}, env), box, info,
  ]);
  let view;
  try {
    view = createView(box, layout);
  } catch (e) {
    box.textContent = `This environment cannot be shown: ${e.message}`;
    view = { show() {}, dispose() {}, ready: Promise.resolve() };
  }
  views.push(view);
  const desiredPlan = desired ? [{ trajectory: desired, style: 'desired', label: 'desired' }] : [];
  view.show(desiredPlan);
  info.textContent = desired ? 'Showing the desired trajectory. Press Run to see yours.' : 'No desired trajectory given.';
  return {
    figure,
    showRun(trajectory) {
      view.show([...desiredPlan, { trajectory, style: 'run', label: 'your run' }]);
      info.textContent = 'Showing your run over the desired trajectory.';
    },
  };
}

function renderCondition(state) {
  const condition = state.current;
  const joint = condition === 'joint';
  const project = state.project ?? {};
  const features = project.features ?? [];
  const space = project.proxy_space ?? { lo: -1, hi: 1 };
  const environments = project.environments ?? [];
  events = createEventQueue({
    send: (e, keepalive) => study.slider(e.environment, e.feature, e.value, { keepalive }),
    onError: (e) => showError('Saving a slider change', e),
  });
  const queue = events;

  const section = card(conditionTitle(condition));
  section.id = 'condition';
  section.dataset.condition = condition;
  section.appendChild(para(joint
    ? 'One set of weights for all environments: Run plans in every environment with the same weights.'
    : 'One set of weights per environment: each panel has its own sliders and Run.', 'hint'));

  const sets = new Map(); // env (or null) → slider set
  const runPlans = async (env, weights, set, figures) => {
    await queue.flush();
    try {
      const reply = await study.run(env, weights);
      clearError();
      for (const plan of reply.plans ?? []) figures.get(plan.environment)?.showRun(plan.trajectory);
      if (Number.isFinite(reply.runs)) set.setRuns(reply.runs);
    } catch (e) {
      showError(`Run${env ? ` in ${env}` : ''}`, e);
      if (e instanceof ApiError && e.status === 409) await load();
    }
  };

  if (joint) {
    const figures = new Map();
    const set = createSliderSet({
      name: 'All environments',
      features,
      space,
      values: storedProxy(state, null) ?? {},
      onCommit: (feature, value) => queue.change(null, feature, value),
      onRun: (weights) => runPlans(null, weights, set, figures),
      runLabel: 'Run in all environments',
    });
    set.setRuns(storedRuns(state, null));
    sets.set(null, set);
    const controls = el('div', { class: 'joint-controls' }, set.element);
    // Every environment at once beside the sliders, as the paper presented joint design.
    const grid = el('div', { class: 'joint-views study-views', style: { '--count': String(environments.length) } });
    for (const { name, layout } of environments) {
      const fig = environmentFigure(name, layout, desiredOf(state, name));
      figures.set(name, fig);
      grid.appendChild(fig.figure);
    }
    section.append(el('div', { class: 'joint-layout' }, [controls, grid]));
  } else {
    const panels = el('div', { class: 'panels study-panels' });
    for (const { name, layout } of environments) {
      const panel = el('article', { class: 'panel', dataset: { environment: name } });
      const figures = new Map();
      const fig = environmentFigure(name, layout, desiredOf(state, name));
      figures.set(name, fig);
      const set = createSliderSet({
        name,
        features,
        space,
        values: storedProxy(state, name) ?? {},
        onCommit: (feature, value) => queue.change(name, feature, value),
        onRun: (weights) => runPlans(name, weights, set, figures),
      });
      set.setRuns(storedRuns(state, name));
      sets.set(name, set);
      panel.append(fig.figure, set.element);
      panels.appendChild(panel);
    }
    section.appendChild(panels);
  }

  // Submit: the current sliders of every set, after the pending slider events.
  const submit = el('button', { type: 'button', class: 'primary', id: 'submit-condition', textContent: 'Submit and continue' });
  section.appendChild(el('div', { class: 'submit-row' }, [
    submit,
    para('Submit when the robot does what the desired trajectories show. You cannot come back to this part.', 'hint'),
  ]));
  submit.addEventListener('click', async () => {
    // The submitted proxies are the sliders the logged events produced: a typed number not yet
    // applied is applied (and logged) first, an invalid one stops the submit.
    const weights = new Map([...sets].map(([env, set]) => [env, set.weights()]));
    if ([...weights.values()].some((w) => w === null)) return;
    submit.disabled = true;
    await queue.flush();
    const body = joint
      ? { condition, proxy: weights.get(null) }
      : { condition, proxies: Object.fromEntries(weights) };
    submit.disabled = false;
    await advance(`Submitting ${conditionTitle(condition)}`, () => study.submit(body), submit);
  });

  stage.replaceChildren(section);
}

// A page hidden or closed: pending slider values go out with keepalive requests.
window.addEventListener('pagehide', () => events?.flush(true));
document.addEventListener('visibilitychange', () => {
  if (document.visibilityState === 'hidden') events?.flush(true);
});

// ---- Questionnaire and the end --------------------------------------------------------------

function renderQuestions(state) {
  const conditions = state.conditions ?? ['independent', 'joint'];
  const form = renderQuestionnaire({
    conditions,
    title: conditionTitle,
    onSubmit: (answers, button, comment) => advance('Sending the answers', () => study.questionnaire(comment ? { answers, comment } : { answers }), button),
  });
  stage.replaceChildren(card('Questionnaire',
    para('For each way of designing, how much do you agree? 1 = strongly disagree, 7 = strongly agree.', 'hint'),
    form));
}

function renderDone() {
  stage.replaceChildren(card('Thank you!',
    para('Your answers and designs have been saved. You can close this page now.')));
}

load();
