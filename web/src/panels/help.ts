// The help overlay (?): every shortcut from the registry and the mouse actions.

import { h } from './dom';
import { MOUSE, shortcuts } from './keys';

export function setupHelp(button: HTMLElement): { toggle(): void } {
  const dialog = h('dialog', { id: 'help', 'aria-label': 'Keyboard and mouse' });
  document.body.append(dialog);
  const render = () => {
    const close = h('button', { class: 'icon', 'aria-label': 'Close help' }, '×');
    close.addEventListener('click', () => dialog.close());
    dialog.replaceChildren(
      h('header', {}, h('h2', {}, 'Keys and mouse'), close),
      h(
        'table',
        { class: 'keys' },
        h('tbody', {}, ...shortcuts().map((s) => h('tr', {}, h('td', {}, h('kbd', {}, s.keys)), h('td', {}, s.label))), ...MOUSE.map(([k, v]) => h('tr', {}, h('td', {}, h('kbd', {}, k)), h('td', {}, v)))),
      ),
    );
  };
  const toggle = () => {
    if (dialog.open) dialog.close();
    else {
      render();
      dialog.showModal();
    }
  };
  button.addEventListener('click', toggle);
  dialog.addEventListener('click', (e) => {
    if (e.target === dialog) dialog.close();
  });
  return { toggle };
}
