// Cancel while a job is certainly running: a MutationObserver in the page clicks Cancel at the
// first progress the job reports (a bar strictly between 0 and 1), in the same task that saw it.
// A click after `toBeVisible` (or a fixed sleep) races the job: on a fast machine it may be done.

import { type Page } from '@playwright/test';

/** Starts watching; resolves with the bar's value when Cancel was clicked. Call it (without
 * awaiting) before starting the job. `bar` and `button` are CSS selectors; the button must be
 * shown (not hidden, laid out). */
export function cancelWhileRunning(page: Page, bar: string, button: string): Promise<number> {
  return page.evaluate(
    ([barSel, buttonSel]) =>
      new Promise<number>((resolve) => {
        const obs = new MutationObserver(() => {
          const b = document.querySelector<HTMLProgressElement>(barSel!);
          const c = document.querySelector<HTMLButtonElement>(buttonSel!);
          if (!b || !c || c.hidden || c.offsetParent === null || !(b.value > 0 && b.value < 1)) return;
          obs.disconnect();
          const at = b.value;
          c.click();
          resolve(at);
        });
        obs.observe(document.body, { attributes: true, childList: true, characterData: true, subtree: true });
      }),
    [bar, button],
  );
}
