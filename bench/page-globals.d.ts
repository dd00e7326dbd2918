// What the benches read inside `page.evaluate`: the app's test hooks (typed in web/src, whose
// strict build this loose check does not include) and the benches' own marks.
interface Window {
  meshscope: any;
  meshscopeCollide: any;
  benchMarks: any;
  __bench: any;
}
interface WebGLRenderingContext {
  __links?: number;
}
interface WebGL2RenderingContext {
  __links?: number;
}
