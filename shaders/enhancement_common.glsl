// Shared by contrast_enhancement.comp and window_enhancement.comp: the contrast enhancement of
// one column entry (sequence_search.hpp's definition), summing its window directly (2R + 1
// reads, twice). Values are taken relative to the entry's own distance, so a common level costs
// no digits and a flat window sums to exactly 0 (and gives e = 0); e = (d - m) / s is then
// -(shifted mean) / s. Every value on the way is `precise`: the sums run w = lo .. hi in that
// order with no fused multiply-add, as written (GLSL otherwise may reorder them).
// The including shader defines `float raw_distance(uint w)`, entry w's distance, before it.

// e of entry i over the window [lo, hi] (lo <= i <= hi).
float enhanced_entry(uint i, uint lo, uint hi) {
  const float center = raw_distance(i);
  precise float sum = 0.0;
  for (uint w = lo; w <= hi; ++w) sum += raw_distance(w) - center;
  const float count = float(hi - lo + 1u);
  precise const float shifted_mean = sum / count;
  precise float squares = 0.0;
  for (uint w = lo; w <= hi; ++w) {
    precise const float x = (raw_distance(w) - center) - shifted_mean;
    squares += x * x;
  }
  precise const float spread = sqrt(squares / count);
  precise const float mean = center + shifted_mean;
  return spread <= 1e-12 * max(1.0, abs(mean)) ? 0.0 : -shifted_mean / spread;
}
