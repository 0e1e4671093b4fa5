// A participant's study (/study/<token>): instructions; per condition (independent: one slider
// set per environment; joint: one set for all) the desired trajectory in each environment, Run
// to see the planner's trajectory over it, Submit; then the other condition; then Q1–Q6 on a
// 7-point scale per condition; a thank-you page. The server keeps the stage: reloading the page
// resumes where the participant was. API: docs/studio.md "Participant".

import { ApiError, request } from '../api.js';
import { createSliderSet } from '../designer/sliders.js';
import { createView } from '../views/index.js';
import { createEventQueue } from './events.js';
import { renderQuestionnaire } from './questionnaire.js';

const $ = (sel) => document.querySelector(sel);
const enc = encodeURIComponent;

// The participant's token: the last segment of /study/<token> (or ?p=<token> when opened as a file).
const token = decodeURIComponent(
  window.location.pathname.replace(/\/+$/, '').split('/').pop() === 'study.html'
    ? new URLSearchParams(window.location.search).get('p') ?? ''
    : window.location.pathname.replace(/\/+$/, '').split('/').pop() ?? '',
);
const base = `/api/study/${enc(token)}`;
const call = (method, path = '', body) => request(method, `${base}${path}`, body);

export const CONDITION_TITLES = { independent: 'Independent design', joint: 'Joint design' };
const conditionTitle = (c) => CONDITION_TITLES[c] ?? c;

// ---- Errors ---------------------------------------------------------------------------------

const banner = $('#error');
function showError(context, error) {
  let text = `${context} failed: ${error?.message ?? error}`;
  if (error instanceof ApiError && error.status === 404) text = `${context} failed: this study link is not valid (${error.message}). Check the link you were given.`;
  if (error instanceof ApiError && error.status === 409) text = `${context} failed: ${error.message}. The page now shows where your study stands.`;
  banner.querySelector('.error-text').textContent = text;
  banner.hidden = false;
  banner.scrollIntoView?.({ block: 'nearest' });
}
function clearError() {
  banner.hidden = true;
}
banner.querySelector('.dismiss').addEventListener('click', clearError);

// ---- Stage rendering ------------------------------------------------------------------------

const stage = $('#stage');
let views = []; // the current condition's views (disposed on every re-render)
let events = null; // the current condition's slider event queue

function disposeViews() {
  for (const v of views) v.dispose();
  views = [];
}

function card(titleText, ...children) {
  const section = document.createElement('section');
  section.className = 'card';
  const h2 = document.createElement('h2');
  h2.textContent = titleText;
  h2.tabIndex = -1;
  section.append(h2, ...children);
  return section;
}

function para(text, className = '') {
  const p = document.createElement('p');
  p.textContent = text;
  if (className) p.className = className;
  return p;
}

function render(state) {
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
    render(await call('GET'));
  } catch (e) {
    stage.replaceChildren(card('Study', para('The study could not be loaded.')));
    showError('Loading the study', e);
  }
}

// A call that changes the stage: on 409 (wrong stage) the page reloads the state.
async function advance(context, method, path, body, button) {
  if (button) button.disabled = true;
  try {
    const state = await call(method, path, body);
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
  const list = document.createElement('ol');
  for (const c of conditions) {
    const li = document.createElement('li');
    li.textContent = c === 'joint'
      ? `${conditionTitle(c)}: one set of sliders applies to every environment at once.`
      : `${conditionTitle(c)}: each environment has its own set of sliders.`;
    list.appendChild(li);
  }
  const features = state.project?.features ?? [];
  const start = document.createElement('button');
  start.type = 'button';
  start.className = 'primary';
  start.id = 'start';
  start.textContent = 'Start the study';
  start.addEventListener('click', () => advance('Starting the study', 'POST', '/start', undefined, start));
  stage.replaceChildren(card('Instructions',
    para('A robot plans its behaviour from a reward: a weighted sum of features'
      + (features.length ? ` (${features.join(', ')})` : '') + '. Your job is to set the weights so that the'
      + ' robot does what is shown as the desired trajectory in every environment.'),
    para('Move the sliders (or type a number), press Run to see what the robot does with those weights,'
      + ' and adjust until you are satisfied. Then press Submit. You will do this twice, in two ways:'),
    list,
    para('Afterwards you answer six short questions about each way. There is no time limit; we record the'
      + ' time you take, your runs and your slider changes.'),
    para('Keyboard: Tab moves between controls; arrow keys move a slider; Enter on a slider runs.', 'hint'),
    start));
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
  const figure = document.createElement('figure');
  figure.className = 'env-view study-view';
  figure.dataset.environment = env;
  const caption = document.createElement('figcaption');
  caption.textContent = env;
  const box = document.createElement('div');
  box.className = 'view-box';
  const info = document.createElement('p');
  info.className = 'plan-info';
  info.setAttribute('aria-live', 'polite');
  figure.append(caption, box, info);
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
    url: `${base}/events`,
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
      const reply = await call('POST', '/run', { environment: env, weights });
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
    const controls = document.createElement('div');
    controls.className = 'joint-controls';
    controls.appendChild(set.element);
    const grid = document.createElement('div');
    grid.className = 'joint-views study-views';
    for (const { name, layout } of environments) {
      const fig = environmentFigure(name, layout, desiredOf(state, name));
      figures.set(name, fig);
      grid.appendChild(fig.figure);
    }
    section.append(controls, grid);
  } else {
    const panels = document.createElement('div');
    panels.className = 'panels study-panels';
    for (const { name, layout } of environments) {
      const panel = document.createElement('article');
      panel.className = 'panel';
      panel.dataset.environment = name;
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
  const submitRow = document.createElement('div');
  submitRow.className = 'submit-row';
  const submit = document.createElement('button');
  submit.type = 'button';
  submit.className = 'primary';
  submit.id = 'submit-condition';
  submit.textContent = 'Submit and continue';
  const submitNote = para('Submit when the robot does what the desired trajectories show. You cannot come back to this part.', 'hint');
  submitRow.append(submit, submitNote);
  section.appendChild(submitRow);
  submit.addEventListener('click', async () => {
    submit.disabled = true;
    await queue.flush();
    const body = joint
      ? { condition, proxy: sets.get(null).weights() }
      : { condition, proxies: Object.fromEntries([...sets].map(([env, set]) => [env, set.weights()])) };
    submit.disabled = false;
    await advance(`Submitting ${conditionTitle(condition)}`, 'POST', '/submit', body, submit);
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
    onSubmit: (answers, button) => advance('Sending the answers', 'POST', '/questionnaire', { answers }, button),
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
