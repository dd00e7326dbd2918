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
    this.remove(id);
    this.models.set(id, object);
    this.scene.add(object);
    this.requestRender();
  }

  object(id: number): THREE.Object3D | undefined {
    return this.models.get(id);
  }

  remove(id: number): void {
    const object = this.models.get(id);
    if (!object) return;
    this.scene.remove(object);
    this.models.delete(id);
    object.traverse((o) => {
      if (o instanceof THREE.Mesh) {
        o.geometry.dispose();
        for (const m of [o.material].flat()) m.dispose();
      }
    });
    this.requestRender();
  }

  setShading(shading: Shading): void {
    for (const object of this.models.values()) {
      object.traverse((o) => {
        if (!(o instanceof THREE.Mesh)) return;
        for (const m of [o.material].flat()) {
          if (m instanceof THREE.MeshStandardMaterial) {
            m.flatShading = shading === 'flat';
            m.wireframe = shading === 'wireframe';
            m.needsUpdate = true;
          }
        }
      });
    }
    this.requestRender();
  }

  /** Points the camera at everything, from the front and a little above, filling the view. */
  frameAll(): void {
    const box = new THREE.Box3();
    for (const object of this.models.values()) box.expandByObject(object);
    if (box.isEmpty()) box.set(new THREE.Vector3(-1, 0, -1), new THREE.Vector3(1, 1, 1));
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
    const size = box.getSize(new THREE.Vector3());
    const extent = Math.max(size.x, size.z) * 1.5;
    this.grid.scale.setScalar(Math.max(extent, 1e-6) / 10);
    this.grid.position.set(sphere.center.x, box.min.y, sphere.center.z);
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

  requestRender(): void {
    if (this.frameRequested) return;
    this.frameRequested = true;
    requestAnimationFrame(() => {
      this.frameRequested = false;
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
