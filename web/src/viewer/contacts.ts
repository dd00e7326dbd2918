// The intersection segments of a collision (the curve where two surfaces cross, computed by the
// core) drawn as screen-space lines a few pixels wide (three's LineSegments2: each segment an
// instanced quad), in world coordinates, as one overlay for the whole scene.
//
// By default they are depth-tested, pulled towards the eye by 1% of their distance (scaling a
// view-space point towards the eye leaves where it lands on screen unchanged, only its depth
// moves), so they win against the two surfaces they lie on, even where one is seen at a grazing
// angle (a polygon offset does not: it scales with the line's own depth slope, not the
// surface's), and hide behind anything further in front; "see through" turns the depth test off
// and draws them last, so the whole curve shows through the surfaces.
//
// Like the highlights, an update reuses everything: one instanced buffer with room to spare, the
// new segments written over the old ones, only the range that changed uploaded, the instance
// count set; a bigger buffer (capacity doubling) only when a list outgrows it.

import * as THREE from 'three';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';
import { LineSegments2 } from 'three/examples/jsm/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/examples/jsm/lines/LineSegmentsGeometry.js';
import type { Viewer } from './viewer';

export const CONTACT_COLOR = 0xffd000;

/** How far towards the eye the lines are drawn, as a share of their distance. */
const PULL = 0.01;

export class ContactLines {
  private readonly material = new LineMaterial({
    color: CONTACT_COLOR,
    linewidth: 3,
    worldUnits: false,
  });
  private readonly lines: LineSegments2;
  private buffer: THREE.InstancedInterleavedBuffer | null = null;
  private segments = 0;
  private visible = true;
  private uploaded = 0;

  constructor(private readonly viewer: Viewer) {
    const end = 'vec4 end = modelViewMatrix * vec4( instanceEnd, 1.0 );';
    this.material.onBeforeCompile = (shader) => {
      shader.vertexShader = shader.vertexShader.replace(end, `${end}\nstart.xyz *= ${(1 - PULL).toFixed(4)};\nend.xyz *= ${(1 - PULL).toFixed(4)};`);
    };
    this.material.customProgramCacheKey = () => `contact-lines-${PULL}`;
    this.lines = new LineSegments2(new LineSegmentsGeometry(), this.material);
    this.lines.name = 'contact-lines';
    // The buffer holds stale segments past the instance count: no bounds to cull by.
    this.lines.frustumCulled = false;
    this.lines.visible = false;
    this.lines.renderOrder = 2;
    const size = new THREE.Vector2();
    viewer.onBeforeRender(() => {
      if (!this.lines.visible) return;
      viewer.renderer.getDrawingBufferSize(size);
      this.material.resolution.copy(size);
      // Pixels on screen, whatever the device pixel ratio.
      this.material.linewidth = 3 * viewer.renderer.getPixelRatio();
    });
    viewer.addOverlay(this.lines);
  }

  /** Draws these segments (6 floats each: two world points), replacing the last ones. */
  set(parts: readonly Float32Array[]): void {
    const floats = parts.reduce((n, p) => n + p.length, 0);
    let allocated = false;
    if (!this.buffer || this.buffer.array.length < floats) {
      allocated = true;
      const capacity = Math.max(floats, 2 * (this.buffer?.array.length ?? 0), 6 * 256);
      this.lines.geometry.dispose();
      const geometry = new LineSegmentsGeometry();
      const buffer = new THREE.InstancedInterleavedBuffer(new Float32Array(capacity), 6, 1);
      buffer.setUsage(THREE.DynamicDrawUsage);
      geometry.setAttribute('instanceStart', new THREE.InterleavedBufferAttribute(buffer, 3, 0));
      geometry.setAttribute('instanceEnd', new THREE.InterleavedBufferAttribute(buffer, 3, 3));
      this.lines.geometry = geometry;
      this.buffer = buffer;
    }
    const out = this.buffer.array as Float32Array;
    let first = -1;
    let last = -1;
    let at = 0;
    for (const p of parts) {
      for (let k = 0; k < p.length; k++, at++) {
        if (allocated || out[at] !== p[k]) {
          out[at] = p[k]!;
          if (first < 0) first = at;
          last = at;
        }
      }
    }
    this.buffer.clearUpdateRanges();
    if (first >= 0) {
      this.buffer.addUpdateRange(first, last - first + 1);
      this.buffer.needsUpdate = true;
    }
    this.uploaded = first < 0 ? 0 : last - first + 1;
    this.segments = floats / 6;
    this.lines.geometry.instanceCount = this.segments;
    this.show();
  }

  clear(): void {
    this.segments = 0;
    this.lines.geometry.instanceCount = 0;
    this.show();
  }

  /** Whether the lines are drawn at all. */
  setVisible(visible: boolean): void {
    this.visible = visible;
    this.show();
  }

  /** Lines through the surfaces (no depth test, drawn last) or only where they are in view. */
  setSeeThrough(through: boolean): void {
    this.material.depthTest = !through;
    this.lines.renderOrder = through ? 10 : 2;
    this.viewer.requestRender();
  }

  /** Segments drawn now (tests, status). */
  count(): number {
    return this.lines.visible ? this.segments : 0;
  }

  /** Floats uploaded by the last `set` (the live-collision bench). */
  lastUpload(): number {
    return this.uploaded;
  }

  private show(): void {
    this.lines.visible = this.visible && this.segments > 0;
    this.viewer.requestRender();
  }
}
