// Renderer, camera, controls and lights. Renders on demand (a frame when something changed),
// not in a loop: on SwiftShader a continuous loop would burn a core for nothing.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export type Shading = 'smooth' | 'flat' | 'wireframe';

/** Standard views: where the camera looks from (y up, the front faces +z). */
export const VIEWS = {
  front: [0, 0, 1],
  back: [0, 0, -1],
  right: [1, 0, 0],
  left: [-1, 0, 0],
  top: [0, 1, 0],
  bottom: [0, -1, 0],
  iso: [1, 1, 1],
} as const satisfies Record<string, [number, number, number]>;
export type ViewName = keyof typeof VIEWS;

export class Viewer {
  readonly renderer: THREE.WebGLRenderer;
  private readonly scene = new THREE.Scene();
  private readonly camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
  private readonly controls: OrbitControls;
  private splitPicking: { left: number; right: number } | null = null;
  private readonly models = new Map<number, THREE.Object3D>();
  private readonly grid: THREE.GridHelper;
  private frameRequested = false;
  private shading: Shading = 'smooth';
  private selectedId: number | null = null;
  private readonly beforeRender: (() => void)[] = [];
  private drawFrame: ((renderer: THREE.WebGLRenderer, scene: THREE.Scene, camera: THREE.PerspectiveCamera) => void) | null = null;
  /** Frames wait while this is set (see `hold`). */
  private held: Promise<void> | null = null;
  private heldUntil = 0;
  /** Waiting for the next frame drawn (see `nextFrame`). */
  private frameWaiters: (() => void)[] = [];
  private readonly selection = new THREE.BoxHelper(new THREE.Object3D(), 0x7fb0d8);
  /** Overlays that help editing (gizmo, selection box, axis indicator): left out of a PNG. */
  private readonly chrome = new Set<THREE.Object3D>();
  private readonly axes = new AxisIndicator();

  constructor(private readonly canvas: HTMLCanvasElement) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.scene.background = new THREE.Color(0x1d2127);

    // A headlight on the camera keeps every side readable as the user orbits; the hemisphere
    // light gives the unlit side some shape.
    this.scene.add(new THREE.HemisphereLight(0xdfe8ff, 0x2a2420, 1.2));
    const headlight = new THREE.DirectionalLight(0xffffff, 2.2);
    headlight.position.set(0.5, 1, 1);
    this.camera.add(headlight);
    this.scene.add(this.camera);

    this.grid = new THREE.GridHelper(10, 20, 0x4a5260, 0x323843);
    this.scene.add(this.grid);
    this.selection.visible = false;
    this.scene.add(this.selection);
    this.chrome.add(this.selection);

    this.camera.position.set(0, 1.5, 4);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => this.requestRender());

    new ResizeObserver(() => this.resize()).observe(canvas.parentElement ?? canvas);
    this.resize();
    // The same framing an empty scene gets after its last model goes: without it the camera
    // looks level along the grid until the first model arrives, and the grid reads as lines.
    this.frameAll();
  }

  /** The WebGL renderer string (unmasked when the browser allows it). */
  rendererInfo(): string {
    const gl = this.renderer.getContext();
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    const name = ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
    const version = gl.getParameter(gl.VERSION);
    return `${String(version)} · ${String(name)}`;
  }

  add(id: number, object: THREE.Object3D): void {
    const old = this.detach(id);
    if (old && old !== object) this.dispose(old);
    this.models.set(id, object);
    shade(object, this.shading);
    this.scene.add(object);
    if (this.selectedId === id) this.updateSelectionBox();
    this.requestRender();
  }

  object(id: number): THREE.Object3D | undefined {
    return this.models.get(id);
  }

  objects(): IterableIterator<THREE.Object3D> {
    return this.models.values();
  }

  /** Takes a model off the screen but keeps it (undo may bring it back). */
  detach(id: number): THREE.Object3D | undefined {
    const object = this.models.get(id);
    if (!object) return undefined;
    this.scene.remove(object);
    this.models.delete(id);
    if (this.selectedId === id) this.updateSelectionBox();
    this.requestRender();
    return object;
  }

  /** Frees an object's GPU resources; `shared(g)` keeps a geometry another object still draws. */
  dispose(object: THREE.Object3D, shared: (g: THREE.BufferGeometry) => boolean = () => false): void {
    object.traverse((o) => {
      if (o instanceof THREE.Mesh) {
        if (!shared(o.geometry)) o.geometry.dispose();
        for (const m of [o.material].flat()) m.dispose();
      }
    });
  }

  setVisible(id: number, visible: boolean): void {
    const object = this.models.get(id);
    if (object) object.visible = visible;
    this.updateSelectionBox();
    this.requestRender();
  }

  /** The selected model gets a box in the accent colour, redrawn as it moves. */
  setSelected(id: number | null): void {
    this.selectedId = id;
    this.updateSelectionBox();
  }

  updateSelectionBox(): void {
    const object = this.selectedId === null ? undefined : this.models.get(this.selectedId);
    if (!object || !object.visible) {
      this.selection.visible = false;
    } else {
      this.selection.setFromObject(object);
      this.selection.visible = true;
    }
    this.requestRender();
  }

  private updateSelectionBoxQuiet(): void {
    const object = this.selectedId === null ? undefined : this.models.get(this.selectedId);
    if (object) this.selection.setFromObject(object);
  }

  /** A world-space ray through a point of the canvas in normalised device coordinates. In a
   * split view (`setSplitPicking`) the ray goes through the half the point is on, with that
   * half's camera (the camera at half the aspect), and `only` names the one model drawn there;
   * otherwise `only` is null. */
  rayAt(ndcX: number, ndcY: number): { origin: [number, number, number]; direction: [number, number, number]; only: number | null } {
    const r = new THREE.Raycaster();
    const split = this.splitPicking;
    if (split) {
      const right = ndcX >= 0;
      const half = this.camera.clone();
      half.aspect = this.camera.aspect / 2;
      half.updateProjectionMatrix();
      r.setFromCamera(new THREE.Vector2(right ? 2 * ndcX - 1 : 2 * ndcX + 1, ndcY), half);
      return { origin: r.ray.origin.toArray() as [number, number, number], direction: r.ray.direction.toArray() as [number, number, number], only: right ? split.right : split.left };
    }
    r.setFromCamera(new THREE.Vector2(ndcX, ndcY), this.camera);
    return { origin: r.ray.origin.toArray() as [number, number, number], direction: r.ray.direction.toArray() as [number, number, number], only: null };
  }

  /** Picks for a split view drawn by a frame drawer: `left` alone on the left half, `right`
   * alone on the right, one camera at half the width each (null: one view). */
  setSplitPicking(pair: { left: number; right: number } | null): void {
    this.splitPicking = pair;
  }

  /** Where a model's box centre lands on the canvas, in CSS pixels from its top left. */
  projectModelCentre(id: number): { x: number; y: number } {
    const object = this.models.get(id);
    if (!object) return { x: -1, y: -1 };
    const c = new THREE.Box3().setFromObject(object).getCenter(new THREE.Vector3()).project(this.camera);
    const r = this.canvas.getBoundingClientRect();
    return { x: ((c.x + 1) / 2) * r.width, y: ((1 - c.y) / 2) * r.height };
  }

  /** Frames one model (double-click). */
  focus(id: number): void {
    const object = this.models.get(id);
    if (object) this.frameBox(new THREE.Box3().setFromObject(object));
  }

  /** Frames the model, or every model when none is given. */
  frameSelected(id: number | null): void {
    if (id !== null && this.models.get(id)?.visible) this.focus(id);
    else this.frameAll();
  }

  /** Looks at the same target from a standard direction, at the same distance. */
  setView(view: ViewName): void {
    const d = new THREE.Vector3(...VIEWS[view]).normalize();
    const distance = this.camera.position.distanceTo(this.controls.target);
    this.camera.position.copy(this.controls.target).addScaledVector(d, distance);
    // Straight down or up, "up" is ambiguous: the top view keeps −z at the top of the screen.
    this.camera.up.set(0, 1, 0);
    if (Math.abs(d.y) > 0.999) this.camera.position.z += distance * 1e-4;
    this.camera.lookAt(this.controls.target);
    this.controls.update();
    this.requestRender();
  }

  /** The camera's direction from its target (tests: which view is on). */
  viewDirection(): [number, number, number] {
    return this.camera.position.clone().sub(this.controls.target).normalize().toArray() as [number, number, number];
  }

  /** An overlay that is drawn while editing but left out of a PNG. */
  addChrome(object: THREE.Object3D): void {
    this.chrome.add(object);
    this.addOverlay(object);
  }

  /** The current view as a PNG: without the gizmo, the selection box and the axis indicator
   * unless `withChrome`. */
  snapshot(withChrome = false): Promise<Blob> {
    const shown = [...this.chrome].filter((o) => o.visible);
    if (!withChrome) for (const o of shown) o.visible = false;
    this.draw(withChrome);
    for (const o of shown) o.visible = true;
    const blob = new Promise<Blob>((resolve, reject) => this.canvas.toBlob((b) => (b ? resolve(b) : reject(new Error('the canvas gave no image'))), 'image/png'));
    // The screen gets its overlays back at the next frame; the image was taken above.
    void blob.finally(() => this.requestRender());
    return blob;
  }

  setTheme(theme: 'light' | 'dark'): void {
    const light = theme === 'light';
    this.scene.background = new THREE.Color(light ? 0xeef1f5 : 0x1d2127);
    const [centre, lines] = light ? [0x9aa4b2, 0xc8ced8] : [0x4a5260, 0x323843];
    const colors = this.grid.geometry.getAttribute('color');
    const c1 = new THREE.Color(centre);
    const c2 = new THREE.Color(lines);
    // GridHelper colours its two centre lines apart from the rest (4 vertices each... of 4 per line).
    const n = colors.count;
    const centreLine = (n / 4) >> 1;
    for (let i = 0; i < n; i++) {
      const c = Math.floor(i / 4) === centreLine ? c1 : c2;
      colors.setXYZ(i, c.r, c.g, c.b);
    }
    colors.needsUpdate = true;
    this.requestRender();
  }

  setShading(shading: Shading): void {
    this.shading = shading;
    for (const object of this.models.values()) shade(object, shading);
    this.requestRender();
  }

  /** Points the camera at everything, from the front and a little above, filling the view. */
  frameAll(): void {
    const box = new THREE.Box3();
    for (const object of this.models.values()) if (object.visible) box.expandByObject(object);
    if (box.isEmpty()) box.set(new THREE.Vector3(-1, 0, -1), new THREE.Vector3(1, 1, 1));
    this.frameBox(box);
    const size = box.getSize(new THREE.Vector3());
    const sphere = box.getBoundingSphere(new THREE.Sphere());
    const extent = Math.max(size.x, size.z) * 1.5;
    this.grid.scale.setScalar(Math.max(extent, 1e-6) / 10);
    this.grid.position.set(sphere.center.x, box.min.y, sphere.center.z);
    this.updateSelectionBox();
    this.requestRender();
  }

  /** Points the camera at a box (a model, a defect), filling the view. */
  frameBox(box: THREE.Box3): void {
    const sphere = box.getBoundingSphere(new THREE.Sphere());
    const fov = THREE.MathUtils.degToRad(this.camera.fov);
    const fitV = sphere.radius / Math.sin(fov / 2);
    const fitH = sphere.radius / Math.sin(Math.atan(Math.tan(fov / 2) * this.camera.aspect));
    const distance = Math.max(fitV, fitH) * 1.05;
    const direction = new THREE.Vector3(0, 0.35, 1).normalize();
    this.camera.position.copy(sphere.center).addScaledVector(direction, distance);
    this.camera.near = distance / 100;
    this.camera.far = distance * 100;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(sphere.center);
    this.controls.update();
    this.requestRender();
  }

  /** Whether each model's bounding box lies wholly inside the camera's view. */
  inView(): Map<number, boolean> {
    this.camera.updateMatrixWorld();
    const frustum = new THREE.Frustum().setFromProjectionMatrix(
      new THREE.Matrix4().multiplyMatrices(this.camera.projectionMatrix, this.camera.matrixWorldInverse),
    );
    const result = new Map<number, boolean>();
    for (const [id, object] of this.models) {
      const box = new THREE.Box3().setFromObject(object);
      const corners = [0, 1, 2, 3, 4, 5, 6, 7].map(
        (i) => new THREE.Vector3(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z),
      );
      result.set(id, corners.every((c) => frustum.containsPoint(c)));
    }
    return result;
  }

  /** The grid's cell size in scene units (the gizmo snaps moves to it). */
  gridStep(): number {
    return (10 / 20) * this.grid.scale.x;
  }

  /** Other views (bounds, highlights, gizmo) hang their objects here. */
  addOverlay(object: THREE.Object3D): void {
    this.scene.add(object);
    this.requestRender();
  }

  removeOverlay(object: THREE.Object3D): void {
    this.scene.remove(object);
    this.requestRender();
  }

  get threeCamera(): THREE.PerspectiveCamera {
    return this.camera;
  }

  get orbit(): OrbitControls {
    return this.controls;
  }

  /** Runs before every frame (overlays that follow a model). */
  onBeforeRender(f: () => void): void {
    this.beforeRender.push(f);
  }

  /** Holds frames until `until` settles or `maxMs` pass, then draws: an overlay that follows a
   * scene change (live collision's highlights) shows in the same frame as the change, so a drag
   * step costs one frame, not two. A newer hold replaces the last but keeps its deadline, so a
   * stream of them never starves the view. */
  hold(until: Promise<unknown>, maxMs: number): void {
    const now = performance.now();
    if (!this.held) this.heldUntil = now + maxMs;
    const wait = Math.max(0, this.heldUntil - now);
    const release: Promise<void> = Promise.race([until.then(() => undefined, () => undefined), new Promise<void>((r) => setTimeout(r, wait))]).then(() => {
      if (this.held !== release) return;
      this.held = null;
      this.requestRender();
    });
    this.held = release;
  }

  requestRender(): void {
    if (this.frameRequested) return;
    this.frameRequested = true;
    requestAnimationFrame(() => {
      this.frameRequested = false;
      if (!this.held) this.drawNow();
    });
  }

  private drawNow(): void {
    for (const f of this.beforeRender) f();
    if (this.selection.visible) this.updateSelectionBoxQuiet();
    this.draw(true);
    for (const f of this.frameWaiters.splice(0)) f();
  }

  /** Resolves once a frame is drawn after this call. A held frame waits for its release, and a
   * resize clears the canvas until the next draw: two frames of the browser's clock are not
   * enough to know the canvas shows the scene as it is now (tests that read pixels). */
  nextFrame(): Promise<void> {
    return new Promise((resolve) => {
      this.frameWaiters.push(resolve);
      this.requestRender();
    });
  }

  /** Replaces how a frame is drawn (a split view draws the scene twice, side by side, with the
   * one camera); null draws it whole again. */
  setFrameDrawer(f: ((renderer: THREE.WebGLRenderer, scene: THREE.Scene, camera: THREE.PerspectiveCamera) => void) | null): void {
    this.drawFrame = f;
    this.requestRender();
  }

  private draw(withAxes: boolean): void {
    if (this.drawFrame) this.drawFrame(this.renderer, this.scene, this.camera);
    else this.renderer.render(this.scene, this.camera);
    if (withAxes) this.axes.draw(this.renderer, this.camera);
  }

  private resize(): void {
    const host = this.canvas.parentElement ?? this.canvas;
    const w = Math.max(1, host.clientWidth);
    const h = Math.max(1, host.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    // A new size clears the canvas: drawn at once (the observer runs before the paint), even
    // while frames are held, or the page shows an empty view until the next frame or the hold's end.
    this.drawNow();
  }
}

function shade(object: THREE.Object3D, shading: Shading): void {
  object.traverse((o) => {
    if (!(o instanceof THREE.Mesh)) return;
    for (const m of [o.material].flat()) {
      if (m instanceof THREE.MeshStandardMaterial && (m.flatShading !== (shading === 'flat') || m.wireframe !== (shading === 'wireframe'))) {
        m.flatShading = shading === 'flat';
        m.wireframe = shading === 'wireframe';
        m.needsUpdate = true;
      }
    }
  });
}

/** A small x/y/z tripod in the bottom-left corner, turned with the camera: which way is up
 * and which side the user looks at, at a glance. Drawn in its own pass over the view. */
class AxisIndicator {
  private readonly scene = new THREE.Scene();
  private readonly camera = new THREE.OrthographicCamera(-1.6, 1.6, 1.6, -1.6, 0.1, 10);
  private readonly root = new THREE.Group();
  /** CSS pixels of the square it takes. */
  static readonly SIZE = 84;

  constructor() {
    const axes: [THREE.Vector3, number, string][] = [
      [new THREE.Vector3(1, 0, 0), 0xe5534b, 'X'],
      [new THREE.Vector3(0, 1, 0), 0x57ab5a, 'Y'],
      [new THREE.Vector3(0, 0, 1), 0x539bf5, 'Z'],
    ];
    // Solid shafts and heads: a one-pixel line would vanish at this size.
    const shaft = new THREE.CylinderGeometry(0.06, 0.06, 0.8, 8).translate(0, 0.4, 0);
    const head = new THREE.ConeGeometry(0.14, 0.3, 12).translate(0, 0.95, 0);
    for (const [dir, color, name] of axes) {
      const material = new THREE.MeshBasicMaterial({ color });
      const arrow = new THREE.Group();
      arrow.add(new THREE.Mesh(shaft, material), new THREE.Mesh(head, material));
      arrow.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir);
      this.root.add(arrow);
      const label = new THREE.Sprite(new THREE.SpriteMaterial({ map: letter(name, color), depthTest: false }));
      label.position.copy(dir).multiplyScalar(1.3);
      label.scale.setScalar(0.45);
      this.root.add(label);
    }
    this.scene.add(this.root);
    this.camera.position.set(0, 0, 5);
  }

  draw(renderer: THREE.WebGLRenderer, main: THREE.Camera): void {
    this.root.quaternion.copy(main.quaternion).invert();
    const size = new THREE.Vector2();
    renderer.getSize(size);
    const s = AxisIndicator.SIZE;
    const autoClear = renderer.autoClear;
    renderer.autoClear = false;
    renderer.clearDepth();
    renderer.setViewport(0, 0, s, s);
    renderer.setScissor(0, 0, s, s);
    renderer.setScissorTest(true);
    renderer.render(this.scene, this.camera);
    renderer.setScissorTest(false);
    renderer.setViewport(0, 0, size.x, size.y);
    renderer.autoClear = autoClear;
  }
}

function letter(text: string, color: number): THREE.CanvasTexture {
  const c = document.createElement('canvas');
  c.width = c.height = 64;
  const g = c.getContext('2d');
  if (g) {
    g.font = 'bold 44px system-ui, sans-serif';
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    g.fillStyle = `#${color.toString(16).padStart(6, '0')}`;
    g.fillText(text, 32, 34);
  }
  const t = new THREE.CanvasTexture(c);
  t.colorSpace = THREE.SRGBColorSpace;
  return t;
}
