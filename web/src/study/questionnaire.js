// Q1–Q6 of the paper (table "Likert Questions"; docs/studio.md), "[process]" replaced by the
// condition's name, each on a 7-point scale (1 strongly disagree … 7 strongly agree) as a radio
// group per condition: arrow keys move within a group, Tab to the next.

/** The six statements; `process` is the condition's name as the participant knows it. */
export function questions(process) {
  return [
    `It was easy to complete ${process}.`,
    `I had a harder time with ${process}.`,
    `${process} was fast to complete.`,
    `${process} took fewer runs.`,
    `${process} was frustrating.`,
    `I went back and forth between different slider values a lot on ${process}.`,
  ];
}

const SCALE = 7;

/**
 * A form with a fieldset per condition and per question. `title(condition)` names a condition;
 * `onSubmit(answers, button)` gets {condition: {q1: 1..7, …, q6}} once every question is answered.
 */
export function renderQuestionnaire({ conditions, title, onSubmit }) {
  const form = document.createElement('form');
  form.className = 'questionnaire';
  form.noValidate = true;
  const missing = document.createElement('p');
  missing.className = 'field-error';
  missing.setAttribute('role', 'status');

  for (const condition of conditions) {
    const block = document.createElement('fieldset');
    block.className = 'likert-condition';
    block.dataset.condition = condition;
    const legend = document.createElement('legend');
    legend.textContent = title(condition);
    block.appendChild(legend);
    questions(title(condition)).forEach((text, i) => {
      const q = `q${i + 1}`;
      const group = document.createElement('fieldset');
      group.className = 'likert';
      group.dataset.question = q;
      const gl = document.createElement('legend');
      gl.textContent = `Q${i + 1}. ${text}`;
      group.appendChild(gl);
      const scale = document.createElement('div');
      scale.className = 'likert-scale';
      const lo = document.createElement('span');
      lo.className = 'likert-end';
      lo.textContent = 'Strongly disagree';
      lo.setAttribute('aria-hidden', 'true');
      scale.appendChild(lo);
      for (let v = 1; v <= SCALE; ++v) {
        const label = document.createElement('label');
        const input = document.createElement('input');
        input.type = 'radio';
        input.name = `${condition}-${q}`;
        input.value = String(v);
        input.required = true;
        const aria = v === 1 ? ' (strongly disagree)' : v === SCALE ? ' (strongly agree)' : '';
        input.setAttribute('aria-label', `${v}${aria}`);
        const span = document.createElement('span');
        span.textContent = String(v);
        span.setAttribute('aria-hidden', 'true');
        label.append(input, span);
        scale.appendChild(label);
      }
      const hi = document.createElement('span');
      hi.className = 'likert-end';
      hi.textContent = 'Strongly agree';
      hi.setAttribute('aria-hidden', 'true');
      scale.appendChild(hi);
      group.appendChild(scale);
      block.appendChild(group);
    });
    form.appendChild(block);
  }

  const button = document.createElement('button');
  button.type = 'submit';
  button.className = 'primary';
  button.id = 'submit-questionnaire';
  button.textContent = 'Send answers';
  form.append(missing, button);

  form.addEventListener('change', () => {
    for (const g of form.querySelectorAll('fieldset.likert[aria-invalid="true"]')) {
      if (g.querySelector('input:checked')) g.removeAttribute('aria-invalid');
    }
    const left = form.querySelectorAll('fieldset.likert[aria-invalid="true"]').length;
    if (missing.textContent) missing.textContent = left ? `Please answer every question (${left} left).` : '';
  });
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    const answers = {};
    let firstMissing = null;
    let count = 0;
    for (const condition of conditions) {
      answers[condition] = {};
      for (let i = 1; i <= 6; ++i) {
        const checked = form.querySelector(`input[name="${condition}-q${i}"]:checked`);
        if (checked) {
          answers[condition][`q${i}`] = Number(checked.value);
        } else {
          count += 1;
          const group = form.querySelector(`fieldset.likert-condition[data-condition="${condition}"] fieldset[data-question="q${i}"]`);
          group.setAttribute('aria-invalid', 'true');
          firstMissing ??= group.querySelector('input');
        }
      }
    }
    if (firstMissing) {
      missing.textContent = `Please answer every question (${count} left).`;
      firstMissing.focus();
      return;
    }
    missing.textContent = '';
    onSubmit(answers, button);
  });
  return form;
}
