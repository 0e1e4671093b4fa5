// The study admin page (/admin): sign in with the admin token (kept in sessionStorage), create a
// study (project, hidden truth weights, condition order, participant count), list the studies,
// show one study's participant links and stages, add participants, download the export.
// API: docs/studio.md "Admin"; every call carries `Authorization: Bearer <token>`.

import { ApiError, request } from '../api.js';
import { formatNumber } from '../designer/format.js';
import { createWeightRows } from '../study/weights.js';

const $ = (sel) => document.querySelector(sel);
const enc = encodeURIComponent;
const TOKEN_KEY = 'ird-studio-admin-token';

// Errors: one banner at the top naming what failed and quoting the server's message.
const banner = $('#error');
function showError(context, error) {
  banner.querySelector('.error-text').textContent = `${context} failed: ${error?.message ?? error}`;
  banner.hidden = false;
  if (error instanceof ApiError && error.status === 401) signOut('The admin token was refused (401). Enter the token printed by ird studio.');
}
function clearError() {
  banner.hidden = true;
}
banner.querySelector('.dismiss').addEventListener('click', clearError);

let token = sessionStorage.getItem(TOKEN_KEY) ?? '';
const admin = (method, path, body) => request(method, path, body, { token });

let projects = [];
let truthRows = null;
let currentStudy = null;

// ---- Sign in / out ----------------------------------------------------------------------------

function signOut(message = '') {
  token = '';
  sessionStorage.removeItem(TOKEN_KEY);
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
    projects = (await request('GET', '/api/projects')).projects ?? [];
  } catch (e) {
    showError('Loading the projects', e);
    return;
  }
  const select = $('#study-project');
  select.replaceChildren(...projects.map((p) => new Option(`${p.title} (${p.id})`, p.id)));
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
  truthRows = createWeightRows({
    name: 'truth',
    features: project.features,
    space: project.proxy_space,
  });
  box.replaceChildren(truthRows.element);
}
$('#study-project').addEventListener('change', showTruthRows);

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
  };
  const button = $('#create-submit');
  button.disabled = true;
  try {
    const created = await admin('POST', '/api/admin/studies', body);
    clearError();
    $('#create-status').textContent = `Study ${created.study} created with ${created.participants?.length ?? 0} participant links.`;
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
  const { studies = [] } = await admin('GET', '/api/admin/studies');
  const body = $('#study-table tbody');
  body.replaceChildren();
  for (const s of studies) {
    const tr = document.createElement('tr');
    tr.dataset.study = s.study;
    for (const value of [s.study, s.title, s.project, s.participants, s.completed]) {
      const td = document.createElement('td');
      td.textContent = String(value ?? '');
      tr.appendChild(td);
    }
    const td = document.createElement('td');
    const open = document.createElement('button');
    open.type = 'button';
    open.className = 'open-study';
    open.textContent = 'Open';
    open.setAttribute('aria-label', `Open study ${s.title}`);
    open.addEventListener('click', () => openStudy(s.study).catch((err) => showError('Opening the study', err)));
    td.appendChild(open);
    tr.appendChild(td);
    body.appendChild(tr);
  }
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
  const s = await admin('GET', `/api/admin/studies/${enc(id)}`);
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
  $('#detail-info').replaceChildren(...info.flatMap(([k, v]) => {
    const dt = document.createElement('dt');
    dt.textContent = k;
    const dd = document.createElement('dd');
    dd.textContent = String(v ?? '');
    return [dt, dd];
  }));

  // Participants: id, stage, link (with a copy button).
  const body = $('#participant-table tbody');
  body.replaceChildren();
  for (const p of participants) {
    const tr = document.createElement('tr');
    tr.dataset.participant = p.id;
    const idCell = document.createElement('td');
    idCell.textContent = String(p.id);
    const stage = document.createElement('td');
    stage.className = 'stage';
    stage.textContent = p.stage ?? '';
    if (p.condition || p.current) stage.textContent += ` (${p.condition ?? p.current})`;
    const linkCell = document.createElement('td');
    if (p.link) {
      const a = document.createElement('a');
      a.className = 'participant-link';
      a.href = absoluteLink(p.link);
      a.textContent = absoluteLink(p.link);
      a.target = '_blank';
      a.rel = 'noopener';
      const copy = document.createElement('button');
      copy.type = 'button';
      copy.className = 'copy-link';
      copy.textContent = 'Copy';
      copy.setAttribute('aria-label', `Copy the link of participant ${p.id}`);
      copy.addEventListener('click', async () => {
        try {
          await navigator.clipboard.writeText(a.href);
          copy.textContent = 'Copied';
        } catch {
          copy.textContent = 'Select the link to copy it';
        }
      });
      linkCell.append(a, ' ', copy);
    }
    tr.append(idCell, stage, linkCell);
    body.appendChild(tr);
  }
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
    await admin('POST', `/api/admin/studies/${enc(currentStudy)}/participants`, { count });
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
  const path = `/api/admin/studies/${enc(currentStudy)}/export?format=${format}`;
  const status = $('#export-status');
  status.textContent = `Preparing the ${format.toUpperCase()} export…`;
  let response;
  try {
    response = await fetch(path, { headers: { Authorization: `Bearer ${token}` } });
  } catch (e) {
    status.textContent = '';
    showError('Downloading the export', new ApiError(0, `The studio server did not answer (${e.message}).`, path));
    return;
  }
  if (!response.ok) {
    let message = `HTTP ${response.status}`;
    try {
      message = (await response.json()).error ?? message;
    } catch { /* not JSON */ }
    status.textContent = '';
    showError('Downloading the export', new ApiError(response.status, message, path));
    return;
  }
  const blob = await response.blob();
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = `study-${currentStudy}.${format}`;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
  status.textContent = `Downloaded study-${currentStudy}.${format} (${blob.size} bytes).`;
}
$('#export-csv').addEventListener('click', () => download('csv'));
$('#export-json').addEventListener('click', () => download('json'));

// ---- Start -----------------------------------------------------------------------------------

if (token) {
  $('#token').value = token;
  signIn(token);
}
