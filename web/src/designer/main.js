// The designer page (index.html): pick a project, design proxies (independent or joint mode),
// Combine, export and import. The session token lives in the address (#session=…), so a reload
// restores the session; the last session per project is remembered for "Start designing".

import { api } from '../common/api.js';
import { $, el, errorBanner } from '../common/dom.js';
import { featureBounds, formatNumber } from '../common/format.js';
import { createSliderSet } from '../common/sliders.js';
import { createCombine } from './combine.js';
import { createDesignPanels } from './panels.js';
import { createTransfer } from './transfer.js';
import { preloadView } from '../views/index.js';

const remembered = (project) => `ird.studio.session.${project}`;

// Errors: one banner at the top, naming what failed and quoting the server's message.
const banner = errorBanner();
const showError = banner.show;
const clearError = banner.clear;

// Writes go out in order (a slider change before the Run that follows it).
let chain = Promise.resolve();
function queue(fn, context, rethrow = false) {
  const p = chain.then(fn);
  chain = p.catch(() => {});
  return p.catch((e) => {
    showError(context, e);
    if (rethrow) throw e;
  });
}

// Resolves once every write queued so far is acknowledged (before Combine and export).
const flush = () => chain;

let projects = [];
let current = null; // {project, session, panels, combine}

const DEFAULT_LETTERS = { road: 'r', grass: 'g', sand: 's', water: 'w', lava: 'l' };

// The grid's terrain letters: from the server when it names them, else the default domain's
// letters for its terrain names, else each feature's first letter.
function terrainsOf(project) {
  if (project.kind !== 'grid') return {};
  if (Array.isArray(project.terrains)) return { terrains: project.terrains };
  const known = project.features.every((f) => f in DEFAULT_LETTERS);
  return { terrains: project.features.map((name) => ({ name, letter: known ? DEFAULT_LETTERS[name] : name[0] })) };
}

function spaceText(project) {
  const b = project.features.map((f) => featureBounds(project.proxy_space, f));
  const same = b.every((x) => x.lo === b[0].lo && x.hi === b[0].hi);
  return same ? `weights from ${formatNumber(b[0].lo)} to ${formatNumber(b[0].hi)}` : 'weights within the proxy space';
}

function setMode(mode) {
  $('#independent').hidden = mode !== 'independent';
  $('#joint').hidden = mode !== 'joint';
  const method = document.querySelector(`input[name=method][value=${mode}]`);
  if (method) method.checked = true;
}

async function openSession(projectId, session) {
  const [project, state] = await Promise.all([api.project(projectId), api.session(session)]);
  current?.panels.dispose();
  current?.combine.dispose();
  $('#posterior').replaceChildren();
  $('#previews').replaceChildren();
  $('#combine-progress').hidden = true;
  $('#transfer-status').textContent = '';

  const viewOptions = terrainsOf(project);
  const ctx = { session, project, state, api, queue, flush, onError: showError, viewOptions };
  const panels = createDesignPanels($('#independent'), $('#joint'), ctx);
  const combine = createCombine(
    {
      button: $('#combine-button'),
      methodInputs: [...document.querySelectorAll('input[name=method]')],
      progress: $('#combine-progress progress'),
      progressText: $('#combine-progress .progress-text'),
      progressBox: $('#combine-progress'),
      posterior: $('#posterior'),
      previews: $('#previews'),
    },
    { ...ctx, onDone: () => clearError() },
  );
  // The goal: true weights of the designer's choosing, planned without touching the session.
  const goal = createSliderSet({
    name: 'Goal',
    features: project.features,
    space: project.proxy_space,
    runLabel: 'Show the goal',
    onRun: async (weights) => {
      try {
        const reply = await api.goal(project.id, weights);
        panels.setGoal(reply.plans);
        $('#goal-hide').hidden = false;
      } catch (e) {
        showError('Showing the goal', e);
      }
    },
  });
  $('#goal-sliders').replaceChildren(goal.element);
  $('#goal-hide').hidden = true;
  current = { project, session, panels, combine };
  document.body.dataset.kind = project.kind;  // the arm's views are drawn larger

  $('#project').value = project.id;
  $('#project-info').textContent =
    `${project.title}. Features ${project.features.join(', ')}; ` +
    `${spaceText(project)}. Session ${session.slice(0, 8)}…`;
  $('#new-session').hidden = false;
  for (const id of ['#design', '#combine', '#transfer']) $(id).hidden = false;
  setMode(document.querySelector('input[name=mode]:checked').value);
  history.replaceState(null, '', `#session=${encodeURIComponent(session)}`);
  localStorage.setItem(remembered(project.id), session);
}

async function startProject(projectId, fresh) {
  clearError();
  let session = fresh ? null : localStorage.getItem(remembered(projectId));
  if (session) {
    try {
      await openSession(projectId, session);
      return;
    } catch {
      session = null; // an old session the server no longer knows: start a new one
    }
  }
  const state = await api.createSession(projectId);
  await openSession(projectId, state.session);
}

// The transfer section is wired once; it always acts on the current session.
createTransfer(
  {
    buttons: { posterior: $('#export-posterior'), weights: $('#export-weights'), proxies: $('#export-proxies') },
    file: $('#import-file'),
    status: $('#transfer-status'),
  },
  {
    api,
    flush,
    onError: showError,
    mode: () => document.querySelector('input[name=mode]:checked').value,
    get session() { return current?.session; },
    get project() { return current?.project; },
    onImported(state, doc) {
      current.panels.apply(state);
      if (doc?.format === 'ird.posterior') current.combine.showImported(doc);
    },
  },
);

$('#goal-hide').addEventListener('click', () => {
  current?.panels.setGoal(null);
  $('#goal-hide').hidden = true;
});

for (const radio of document.querySelectorAll('input[name=mode]')) {
  radio.addEventListener('change', () => setMode(radio.value));
}

$('#project-form').addEventListener('submit', async (e) => {
  e.preventDefault();
  try {
    await startProject($('#project').value, false);
    $('#design').focus();
  } catch (err) {
    showError('Opening the project', err);
  }
});
$('#new-session').addEventListener('click', async () => {
  try {
    await startProject($('#project').value, true);
  } catch (err) {
    showError('Starting a new session', err);
  }
});

async function boot() {
  try {
    ({ projects } = await api.projects());
  } catch (e) {
    showError('Loading the projects', e);
    return;
  }
  const select = $('#project');
  select.replaceChildren(
    ...projects.map((p) => el('option', { value: p.id, textContent: `${p.title} (${p.kind}, ${p.environments.length} environments)` })),
  );
  select.disabled = projects.length === 0;
  if (projects.length === 0) showError('Loading the projects', new Error('the server has no projects (start it with --project FILE)'));

  // A session in the address: restore it (its project comes from the session).
  const match = /session=([^&]+)/.exec(location.hash);
  if (match) {
    const session = decodeURIComponent(match[1]);
    try {
      const state = await api.session(session);
      await openSession(state.project, session);
    } catch (e) {
      showError('Restoring the session in the address', e);
    }
  }
  document.body.dataset.ready = 'true';
  // The 3-D view's module (three.js, ~140 kB compressed) when an arm project is listed, once the
  // page is idle: opening that project then draws at once instead of fetching and parsing it.
  const kinds = new Set(projects.map((p) => p.kind));
  const idle = window.requestIdleCallback ?? ((f) => setTimeout(f, 200));
  for (const kind of kinds) idle(() => preloadView(kind));
}

boot();
