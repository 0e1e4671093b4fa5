// The study admin page (/admin): sign in with the admin token (kept in sessionStorage), create a
// study (project, hidden truth weights, condition order, participant count), list the studies,
// show one study's participant links and stages, add participants, download the export, and
// follow its results and analysis (results.js).
// API: docs/studio.md "Admin"; every call carries `Authorization: Bearer <token>`.

import { ApiError, adminApi } from '../common/api.js';
import { $, el, errorBanner, saveFile } from '../common/dom.js';
import { featureBounds, formatNumber } from '../common/format.js';
import { createSliderSet } from '../common/sliders.js';
import { followResults } from './results.js';

const TOKEN_KEY = 'ird-studio-admin-token';

// Errors: one banner at the top naming what failed and quoting the server's message.
const banner = errorBanner();
function showError(context, error) {
  banner.show(context, error);
  if (error instanceof ApiError && error.status === 401) signOut('The admin token was refused (401). Enter the token printed by ird studio.');
}
const clearError = banner.clear;

let token = sessionStorage.getItem(TOKEN_KEY) ?? '';
const admin = adminApi(() => token);

let projects = [];
let truthRows = null;
let currentStudy = null;
let stopResults = null;  // stops the open study's results updates

// ---- Sign in / out ----------------------------------------------------------------------------

function signOut(message = '') {
  token = '';
  sessionStorage.removeItem(TOKEN_KEY);
  stopResults?.();
  stopResults = null;
  for (const id of ['#create', '#studies', '#detail']) $(id).hidden = true;
  $('#sign-out').hidden = true;
  $('#token-status').textContent = message;
  $('#token').value = '';
}

async function signIn(candidate) {
  token = candidate;
  $('#token-status').textContent = 'Checking the token…';
  try {
    await loadStudies();
  } catch (e) {
    token = '';
    $('#token-status').textContent = '';
    showError('Signing in', e);
    return;
  }
  sessionStorage.setItem(TOKEN_KEY, token);
  clearError();
  $('#token-status').textContent = 'Signed in.';
  $('#sign-out').hidden = false;
  $('#create').hidden = false;
  $('#studies').hidden = false;
  if (projects.length === 0) await loadProjects();
}

$('#token-form').addEventListener('submit', (e) => {
  e.preventDefault();
  const value = $('#token').value.trim();
  if (value) signIn(value);
});
$('#sign-out').addEventListener('click', () => signOut('Signed out.'));

// ---- New study -------------------------------------------------------------------------------

async function loadProjects() {
  try {
    projects = (await admin.projects()).projects ?? [];
  } catch (e) {
    showError('Loading the projects', e);
    return;
  }
  $('#study-project').replaceChildren(...projects.map((p) => el('option', { value: p.id, textContent: `${p.title} (${p.id})` })));
  showTruthRows();
}

function showTruthRows() {
  const project = projects.find((p) => p.id === $('#study-project').value);
  const box = $('#truth-rows');
  if (!project) {
    box.replaceChildren();
    truthRows = null;
    return;
  }
  // The same slider rows as the designer's, without a Run button.
  truthRows = createSliderSet({
    name: 'truth',
    features: project.features,
    space: project.proxy_space,
    runLabel: null,
    onCommit: () => showTruthWarnings(project),
  });
  box.replaceChildren(truthRows.element);
  showTruthWarnings(project);
}
$('#study-project').addEventListener('change', showTruthRows);

// The server's rule (truth_warnings): a true weight within 5 % of the span of a side of the
// proxy space cannot be reached by the posterior mean, so even a perfect design keeps regret.
function edgeWarnings(project, truth) {
  return project.features.flatMap((f) => {
    const { lo, hi } = featureBounds(project.proxy_space, f);
    const margin = 0.05 * (hi - lo);
    const v = truth?.[f];
    if (!Number.isFinite(v) || (v - lo > margin && hi - v > margin)) return [];
    return [`truth.${f} = ${formatNumber(v)} is on the edge of the proxy space [${formatNumber(lo)}, ${formatNumber(hi)}]: `
      + 'the posterior mean lies inside it, so even a perfect independent design cannot reach zero regret'];
  });
}
function showTruthWarnings(project) {
  const truth = Object.fromEntries(
    [...document.querySelectorAll('#truth-rows .slider-row')].map((row) => [row.dataset.feature, Number(row.querySelector('input[type="number"]').value)]),
  );
  $('#truth-warnings').replaceChildren(...edgeWarnings(project, truth).map((w) => el('li', {}, w)));
}

$('#create-form').addEventListener('submit', async (e) => {
  e.preventDefault();
  const status = $('#create-error');
  status.textContent = '';
  $('#create-status').textContent = '';
  const title = $('#study-title').value.trim();
  const participants = Number($('#study-participants').value);
  if (!title) {
    status.textContent = 'Give the study a title.';
    $('#study-title').focus();
    return;
  }
  if (!Number.isInteger(participants) || participants < 1 || participants > 1000) {
    status.textContent = 'Participants: a whole number from 1 to 1000.';
    $('#study-participants').setAttribute('aria-invalid', 'true');
    $('#study-participants').focus();
    return;
  }
  $('#study-participants').removeAttribute('aria-invalid');
  const truth = truthRows?.weights();
  if (!truth) {
    status.textContent = truthRows ? truthRows.problem() : 'Pick a project.';
    return;
  }
  const body = {
    title,
    project: $('#study-project').value,
    truth,
    order: document.querySelector('input[name="order"]:checked').value,
    participants,
    instructions: $('#study-instructions').value.trim(),
    consent: $('#study-consent').value.trim(),
  };
  const button = $('#create-submit');
  button.disabled = true;
  try {
    const created = await admin.createStudy(body);
    clearError();
    $('#create-status').textContent = `Study ${created.study} created with ${created.participants?.length ?? 0} participant links.`
      + (created.warnings?.length ? ` Warning: ${created.warnings.join('; ')}.` : '');
    await loadStudies();
    await openStudy(created.study);
  } catch (err) {
    showError('Creating the study', err);
  } finally {
    button.disabled = false;
  }
});

// ---- Study list ------------------------------------------------------------------------------

async function loadStudies() {
  const { studies = [] } = await admin.studies();
  $('#study-table tbody').replaceChildren(...studies.map((s) => el('tr', { dataset: { study: s.study } }, [
    ...[s.study, s.title, s.project, s.participants, s.completed].map((v) => el('td', {}, String(v ?? ''))),
    el('td', {}, el('button', {
      type: 'button',
      class: 'open-study',
      textContent: 'Open',
      attrs: { 'aria-label': `Open study ${s.title}` },
      on: { click: () => openStudy(s.study).catch((err) => showError('Opening the study', err)) },
    })),
  ])));
  $('#no-studies').hidden = studies.length > 0;
  $('#study-table').hidden = studies.length === 0;
}

$('#refresh').addEventListener('click', async () => {
  try {
    await loadStudies();
    if (currentStudy) await openStudy(currentStudy, { focus: false });
    clearError();
  } catch (e) {
    showError('Refreshing', e);
  }
});

// ---- One study -------------------------------------------------------------------------------

const absoluteLink = (link) => new URL(link, window.location.origin).href;

async function openStudy(id, { focus = true } = {}) {
  const s = await admin.study(id);
  if (currentStudy !== id || !stopResults) {
    stopResults?.();
    // As participants move on, their stages and the progress here follow (openStudy again keeps
    // these updates running: same study).
    stopResults = followResults(id, admin, showError, () => {
      openStudy(id, { focus: false }).then(loadStudies).catch((err) => showError('Refreshing the study', err));
    });
  }
  currentStudy = id;
  const section = $('#detail');
  section.hidden = false;
  section.dataset.study = id;
  $('#detail-title').textContent = `Study ${id}: ${s.title ?? ''}`;

  // Summary: project, order, truth, progress.
  const participants = Array.isArray(s.participants) ? s.participants : [];
  const done = participants.filter((p) => p.stage === 'done').length;
  const info = [
    ['Project', s.project],
    ['Order', s.order],
    ['Truth', s.truth ? Object.entries(s.truth).map(([k, v]) => `${k} ${formatNumber(v)}`).join(', ') : ''],
    ['Progress', `${done} of ${participants.length} done`],
  ];
  if (s.instructions) info.push(['Instructions', s.instructions]);
  if (s.consent) info.push(['Consent', s.consent]);
  $('#detail-info').replaceChildren(...info.flatMap(([k, v]) => [el('dt', {}, k), el('dd', {}, String(v ?? ''))]));
  $('#detail-warnings').replaceChildren(...(s.warnings ?? []).map((w) => el('li', {}, w)));

  // Participants: id, stage, link (with a copy button).
  $('#participant-table tbody').replaceChildren(...participants.map((p) => {
    const stage = (p.stage ?? '') + (p.condition || p.current ? ` (${p.condition ?? p.current})` : '');
    let link = null;
    if (p.link) {
      const href = absoluteLink(p.link);
      const copy = el('button', {
        type: 'button',
        class: 'copy-link',
        textContent: 'Copy',
        attrs: { 'aria-label': `Copy the link of participant ${p.id}` },
        on: {
          click: async () => {
            try {
              await navigator.clipboard.writeText(href);
              copy.textContent = 'Copied';
            } catch {
              copy.textContent = 'Select the link to copy it';
            }
          },
        },
      });
      link = [el('a', { class: 'participant-link', href, textContent: href, target: '_blank', rel: 'noopener' }), ' ', copy];
    }
    return el('tr', { dataset: { participant: p.id } }, [
      el('td', {}, String(p.id)),
      el('td', { class: 'stage' }, stage),
      el('td', {}, link),
    ]);
  }));
  if (focus) section.focus();
}

$('#more-form').addEventListener('submit', async (e) => {
  e.preventDefault();
  const count = Number($('#more-count').value);
  if (!currentStudy || !Number.isInteger(count) || count < 1) {
    $('#more-count').setAttribute('aria-invalid', 'true');
    return;
  }
  $('#more-count').removeAttribute('aria-invalid');
  try {
    await admin.addParticipants(currentStudy, count);
    await openStudy(currentStudy, { focus: false });
    await loadStudies();
    clearError();
  } catch (err) {
    showError('Adding participants', err);
  }
});

// Downloads need the bearer header, so the export is fetched and saved from a blob.
async function download(format) {
  if (!currentStudy) return;
  const status = $('#export-status');
  status.textContent = `Preparing the ${format.toUpperCase()} export…`;
  let blob;
  try {
    blob = await admin.exportFile(currentStudy, format);
  } catch (e) {
    status.textContent = '';
    showError('Downloading the export', e);
    return;
  }
  saveFile(`study-${currentStudy}.${format}`, blob);
  status.textContent = `Downloaded study-${currentStudy}.${format} (${blob.size} bytes).`;
}
$('#export-csv').addEventListener('click', () => download('csv'));
$('#export-json').addEventListener('click', () => download('json'));

// ---- Start -----------------------------------------------------------------------------------

if (token) {
  $('#token').value = token;
  signIn(token);
}
