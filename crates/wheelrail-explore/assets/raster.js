// Density rasteriser for dense point clouds (Poincaré map, phase plane): hits per pixel
// counted in a Uint32Array, mapped through a log-alpha ramp, blended over what the plot
// already drew (background and grid) and written back with putImageData: CPU only, so it
// behaves the same in headless Chromium as on a laptop (scripts/explorer_latency.mjs
// measures a 10^6-point frame).

// Points are given normalised to the view window: (0, 0) is the lower left corner of the
// plot area, (1, 1) the upper right; points outside are skipped.
export function countHits(xs, ys, w, h, keep) {
  const counts = new Uint32Array(w * h);
  let max = 0;
  const n = Math.min(xs.length, ys.length);
  for (let i = 0; i < n; i++) {
    if (keep && !keep(i)) continue;
    const fx = xs[i], fy = ys[i];
    if (!(fx >= 0 && fx <= 1 && fy >= 0 && fy <= 1)) continue;
    const px = Math.min(w - 1, (fx * w) | 0);
    const py = Math.min(h - 1, ((1 - fy) * h) | 0);
    const k = py * w + px;
    const c = ++counts[k];
    if (c > max) max = c;
  }
  return { counts, max };
}

// Blends layers of counts ({counts, max, rgb}) into the plot area of `ctx` at `box`
// (device pixels: left, top, width, height). Alpha = 0.35 + 0.65·ln(1+c)/ln(1+max), so a
// single hit stays visible and dense regions saturate.
// `dot` is the side in pixels of the square each hit paints (1 for dense clouds; more for
// sparse ones, such as the few points of a periodic orbit, so that they can be seen).
export function blend(ctx, box, layers, dot = 1) {
  const { left, top, width, height } = box;
  if (width < 1 || height < 1) return 0;
  const img = ctx.getImageData(left, top, width, height);
  const px = img.data;
  let inked = 0;
  for (const layer of layers) {
    if (!layer.max) continue;
    const norm = 1 / Math.log1p(layer.max);
    const [r, g, b] = layer.rgb;
    const counts = layer.counts;
    for (let k = 0; k < counts.length; k++) {
      const c = counts[k];
      if (!c) continue;
      const a = 0.35 + 0.65 * Math.log1p(c) * norm;
      const x0 = k % width, y0 = (k / width) | 0;
      const lo = -((dot - 1) >> 1), hi = dot >> 1;
      for (let dy = lo; dy <= hi; dy++) {
        const y = y0 + dy;
        if (y < 0 || y >= height) continue;
        for (let dx = lo; dx <= hi; dx++) {
          const x = x0 + dx;
          if (x < 0 || x >= width) continue;
          const o = 4 * (y * width + x);
          px[o] = px[o] * (1 - a) + r * a;
          px[o + 1] = px[o + 1] * (1 - a) + g * a;
          px[o + 2] = px[o + 2] * (1 - a) + b * a;
          px[o + 3] = 255;
        }
      }
      inked++;
    }
  }
  ctx.putImageData(img, left, top);
  return inked;
}

// FNV-1a over the bytes of typed arrays: a fingerprint of a view's data for the tests.
export function fnv1a(...arrays) {
  let h = 0x811c9dc5;
  for (const a of arrays) {
    const bytes = new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
    for (let i = 0; i < bytes.length; i++) {
      h ^= bytes[i];
      h = Math.imul(h, 0x01000193) >>> 0;
    }
  }
  return h.toString(16).padStart(8, '0');
}
