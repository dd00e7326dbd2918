import type { Page } from '@playwright/test';

/** Serves every response `page` gets without the isolation headers. Call before `goto`. */
export declare function withoutIsolation(page: Page): Promise<void>;
