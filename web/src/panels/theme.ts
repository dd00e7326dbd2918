// Light and dark themes: the system's choice (prefers-color-scheme) until the user picks one,
// which is remembered in this browser.

export type Theme = 'light' | 'dark';

const KEY = 'meshscope.theme';

export function setupTheme(button: HTMLElement, onChange: (t: Theme) => void): { toggle(): void; current(): Theme } {
  const media = window.matchMedia('(prefers-color-scheme: light)');
  const stored = (): Theme | null => {
    try {
      const v = localStorage.getItem(KEY);
      return v === 'light' || v === 'dark' ? v : null;
    } catch {
      return null;
    }
  };
  let theme: Theme = stored() ?? (media.matches ? 'light' : 'dark');
  const apply = () => {
    document.documentElement.dataset.theme = theme;
    button.textContent = theme === 'dark' ? '☀ Light' : '☾ Dark';
    button.title = `Switch to the ${theme === 'dark' ? 'light' : 'dark'} theme (T)`;
    onChange(theme);
  };
  media.addEventListener('change', () => {
    if (stored() === null) {
      theme = media.matches ? 'light' : 'dark';
      apply();
    }
  });
  const toggle = () => {
    theme = theme === 'dark' ? 'light' : 'dark';
    try {
      localStorage.setItem(KEY, theme);
    } catch {
      // Private mode: the choice lasts for this page only.
    }
    apply();
  };
  button.addEventListener('click', toggle);
  apply();
  return { toggle, current: () => theme };
}
