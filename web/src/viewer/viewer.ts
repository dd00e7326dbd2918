// Renderer, camera, controls and lights. Renders on demand (a frame when something changed),
// not in a loop: on SwiftShader a continuous loop would burn a core for nothing.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export type Shading = 'smooth' | 'flat' | 'wireframe';

export class Viewer {
  readonly renderer: THREE.WebGLRenderer;
  private readonly scene = new THREE.Scene();
  private readonly camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
  private readonly controls: OrbitControls;
  private readonly models = new Map<number, THREE.Object3D>();
  private readonly grid: THREE.GridHelper;
  private frameRequested = false;
  private shading: Shading = 'smooth';
  private selectedId: number | null = null;
  private readonly beforeRender: (() => void)[] = [];
  private readonly selection = new THREE.BoxHelper(new THREE.Object3D(), 0x7fb0d8);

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

  /** A world-space ray through a point of the canvas in normalised device coordinates. */
  rayAt(ndcX: number, ndcY: number): { origin: [number, number, number]; direction: [number, number, number] } {
    const r = new THREE.Raycaster();
    r.setFromCamera(new THREE.Vector2(ndcX, ndcY), this.camera);
    return { origin: r.ray.origin.toArray() as [number, number, number], direction: r.ray.direction.toArray() as [number, number, number] };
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

  /** The current view as a PNG. */
  snapshot(): Promise<Blob> {
    this.renderer.render(this.scene, this.camera);
    return new Promise((resolve, reject) => this.canvas.toBlob((b) => (b ? resolve(b) : reject(new Error('the canvas gave no image'))), 'image/png'));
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

  private frameBox(box: THREE.Box3): void {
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

  requestRender(): void {
    if (this.frameRequested) return;
    this.frameRequested = true;
    requestAnimationFrame(() => {
      this.frameRequested = false;
      for (const f of this.beforeRender) f();
      if (this.selection.visible) this.updateSelectionBoxQuiet();
      this.renderer.render(this.scene, this.camera);
    });
  }

  private resize(): void {
    const host = this.canvas.parentElement ?? this.canvas;
    const w = Math.max(1, host.clientWidth);
    const h = Math.max(1, host.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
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
