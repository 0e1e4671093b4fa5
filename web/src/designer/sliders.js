// A labelled slider set: per feature a range input and a number input showing the same value,
// and a Run button. Keyboard: Tab moves through slider, number, next slider…, Run; arrows,
// PageUp/PageDown, Home/End move a slider; a typed number applies on Enter or on leaving the
// field; Enter on a slider or in a number field runs.

import { featureBounds, formatNumber } from './format.js';

let uid = 0;

/** A slider step: a round number near 1/100 of the span (0.01 for [-1, -0.05]). */
export function sliderStep(lo, hi) {
  return 10 ** Math.round(Math.log10((hi - lo) / 100));
}

/**
 * Builds the form. `features`: names; `space`: the proxy space {lo, hi} (numbers, or objects
 * keyed by feature); `values`: {feature: number};
 * `onCommit(feature, value)`: a value was set (slider released or moved by key, number entered);
 * `onRun(weights)`: Run was asked for; may return a promise (the form is busy until it settles).
 * Returns {element, weights(), setValues(values), setRuns(n), focus()}.
 */
export function createSliderSet({ name, features, space, values, onCommit, onRun, runLabel = 'Run' }) {
  const id = `s${++uid}`;
  const state = {};
  const rows = new Map();

  const form = document.createElement('form');
  form.className = 'sliders';
  form.noValidate = true;
  form.setAttribute('aria-label', `${name}: weights`);

  const clampNote = document.createElement('p');
  clampNote.className = 'field-error';
  clampNote.setAttribute('role', 'status');

  for (const feature of features) {
    const { lo, hi } = featureBounds(space, feature);
    const step = sliderStep(lo, hi);
    const row = document.createElement('div');
    row.className = 'slider-row';
    row.dataset.feature = feature;
    const rangeId = `${id}-${feature}-range`;
    const label = document.createElement('label');
    label.htmlFor = rangeId;
    label.textContent = feature;

    const range = document.createElement('input');
    range.type = 'range';
    range.id = rangeId;
    range.min = String(lo);
    range.max = String(hi);
    range.step = String(step);

    const number = document.createElement('input');
    number.type = 'number';
    number.min = String(lo);
    number.max = String(hi);
    number.step = 'any';
    number.inputMode = 'decimal';
    number.setAttribute('aria-label', `${feature} value`);

    row.append(label, range, number);
    form.appendChild(row);
    rows.set(feature, { range, number, row, lo, hi });

    range.addEventListener('input', () => {
      number.value = formatNumber(Number(range.value));
      number.removeAttribute('aria-invalid');
    });
    range.addEventListener('change', () => set(feature, Number(range.value), true));
    range.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') {
        e.preventDefault();
        form.requestSubmit();
      }
    });
    number.addEventListener('change', () => applyTyped(feature));
  }

  const actions = document.createElement('div');
  actions.className = 'actions';
  const run = document.createElement('button');
  run.type = 'submit';
  run.className = 'run primary';
  run.textContent = runLabel;
  const runs = document.createElement('span');
  runs.className = 'run-count';
  runs.setAttribute('aria-live', 'polite');
  actions.append(run, runs);
  form.append(clampNote, actions);

  // Sets a feature's value in both inputs; `commit` reports it to the caller.
  function set(feature, value, commit) {
    const { range, number } = rows.get(feature);
    const changed = state[feature] !== value;
    state[feature] = value;
    range.value = String(value);
    number.value = formatNumber(value);
    number.removeAttribute('aria-invalid');
    if (commit && changed) onCommit?.(feature, value);
  }

  // Reads a typed number; out of range or not a number: marked invalid, nothing applied.
  function applyTyped(feature) {
    const { number, lo, hi } = rows.get(feature);
    const text = number.value.trim();
    const value = Number(text);
    if (text === '' || !Number.isFinite(value) || value < lo || value > hi) {
      number.setAttribute('aria-invalid', 'true');
      clampNote.textContent = `${feature}: enter a number from ${formatNumber(lo)} to ${formatNumber(hi)}.`;
      return false;
    }
    clampNote.textContent = '';
    set(feature, value, true);
    return true;
  }

  form.addEventListener('submit', async (e) => {
    e.preventDefault();
    // A number typed and not yet applied (Enter pressed in its field) counts.
    for (const feature of features) {
      const { number } = rows.get(feature);
      if (number.value.trim() !== formatNumber(state[feature])) {
        if (!applyTyped(feature)) {
          number.focus();
          return;
        }
      }
    }
    if (run.disabled) return;
    run.disabled = true;
    form.setAttribute('aria-busy', 'true');
    try {
      await onRun?.({ ...state });
    } finally {
      run.disabled = false;
      form.removeAttribute('aria-busy');
    }
  });

  const api = {
    element: form,
    weights: () => ({ ...state }),
    setValues(v) {
      for (const feature of features) {
        const { lo, hi } = rows.get(feature);
        const value = Number.isFinite(v?.[feature]) ? v[feature] : (lo + hi) / 2;
        set(feature, value, false);
      }
    },
    setRuns(n) {
      runs.textContent = `Runs: ${n}`;
      runs.dataset.runs = String(n);
    },
    focus() {
      rows.get(features[0])?.range.focus();
    },
  };
  api.setValues(values);
  api.setRuns(0);
  return api;
}
