// Types of scenes.mjs for the TypeScript specs (tests/peers.spec.ts); the benches check the
// .mjs itself through its JSDoc.
export declare const SCENES: { a: string; b: string; scale: number; move: [number, number, number]; want: number; meshlib: { build: number; first: number; warm: number } }[];
