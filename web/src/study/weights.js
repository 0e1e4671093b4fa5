// Weight rows without a Run button, for forms that have their own (the admin's truth weights):
// per feature a range input and a number input showing the same value. A typed number applies
// on change; out of range or not a number marks the field invalid.

import { formatNumber } from '../designer/format.js';
import { sliderStep } from '../designer/sliders.js';

let uid = 0;

/**
 * `features`: names; `space`: {lo, hi}; `values` (optional): {feature: number}, default the
 * middle of the space. Returns {element, weights() → {feature: value} or null when a typed number
 * is invalid, problem() → the first invalid field's message}.
 */
export function createWeightRows({ name, features, space, values = {} }) {
  const id = `w${++uid}`;
  const { lo, hi } = space;
  const step = sliderStep(lo, hi);
  const box = document.createElement('div');
  box.className = 'sliders weight-rows';
  const rows = new Map();

  for (const feature of features) {
    const row = document.createElement('div');
    row.className = 'slider-row';
    row.dataset.feature = feature;
    const range = document.createElement('input');
    range.type = 'range';
    range.id = `${id}-${feature}`;
    range.min = String(lo);
    range.max = String(hi);
    range.step = String(step);
    const label = document.createElement('label');
    label.htmlFor = range.id;
    label.textContent = feature;
    const number = document.createElement('input');
    number.type = 'number';
    number.min = String(lo);
    number.max = String(hi);
    number.step = 'any';
    number.setAttribute('aria-label', `${name} ${feature} value`);
    const value = Number.isFinite(values[feature]) ? values[feature] : Number(((lo + hi) / 2).toFixed(4));
    range.value = String(value);
    number.value = formatNumber(value);
    range.addEventListener('input', () => {
      number.value = formatNumber(Number(range.value));
      number.removeAttribute('aria-invalid');
    });
    number.addEventListener('change', () => {
      const v = Number(number.value);
      if (number.value.trim() !== '' && Number.isFinite(v) && v >= lo && v <= hi) {
        range.value = String(v);
        number.removeAttribute('aria-invalid');
      } else {
        number.setAttribute('aria-invalid', 'true');
      }
    });
    row.append(label, range, number);
    box.appendChild(row);
    rows.set(feature, number);
  }

  const read = () => {
    const out = {};
    for (const [feature, number] of rows) {
      const v = Number(number.value);
      if (number.value.trim() === '' || !Number.isFinite(v) || v < lo || v > hi) {
        number.setAttribute('aria-invalid', 'true');
        return { error: `${feature}: enter a number from ${formatNumber(lo)} to ${formatNumber(hi)}.`, field: number };
      }
      out[feature] = v;
    }
    return { weights: out };
  };
  return {
    element: box,
    weights() {
      const r = read();
      if (r.error) {
        r.field.focus();
        return null;
      }
      return r.weights;
    },
    problem: () => read().error ?? '',
  };
}
