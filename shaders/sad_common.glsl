// Shared by sad_match.comp, sad_listed.comp and similarity_matrix.comp: the template geometry
// (specialisation constants) and the SAD of one query against one template at every offset,
// exactly as SadShape (engine/include/ratslam/engine/sad_match.hpp) documents it.
//
// Pixels are 8-bit, packed four to a uint, little-endian (pixel i of an image is byte i & 3 of
// word i >> 2); each image starts on a word boundary (STRIDE_WORDS words per image).
// The including shader declares `templates_words[]` and `query_words[]` before including this.

layout(constant_id = 0) const uint LOCAL_SIZE = 64;  // workgroup size x (a power of two)
layout(constant_id = 1) const uint WIDTH = 1;         // template columns X
layout(constant_id = 2) const uint HEIGHT = 1;        // template rows Y
layout(constant_id = 3) const uint SHIFT = 0;         // S (normal mode)
layout(constant_id = 4) const uint STEP = 1;          // offset step
layout(constant_id = 5) const uint PANORAMIC = 0;     // 1: offsets wrap around the columns
layout(constant_id = 6) const uint STRIDE_WORDS = 1;  // words per packed image

const uint NO_MATCH = 0xFFFFFFFFu;

uint pixel_of(uint word, uint i) { return (word >> ((i & 3u) * 8u)) & 0xFFu; }

uint template_pixel(uint base, uint i) { return pixel_of(templates_words[base + (i >> 2)], i); }

uint query_pixel(uint base, uint i) { return pixel_of(query_words[base + (i >> 2)], i); }

uint absdiff(uint a, uint b) { return a > b ? a - b : b - a; }

// Offsets searched: o = k * STEP for k < OFFSETS (SadShape::offset_count()).
const uint LAST_OFFSET = PANORAMIC != 0u ? WIDTH - 1u : 2u * SHIFT;
const uint OFFSETS = LAST_OFFSET / STEP + 1u;
// Rows up to this width are unpacked once into private arrays and every offset is swept from
// there (one read of the template per query); wider ones read the buffer once per offset.
const uint MAX_CACHED_WIDTH = 256u;
const uint ROW_CACHE = WIDTH <= MAX_CACHED_WIDTH ? WIDTH : 1u;
const uint SAD_SLOTS = WIDTH <= MAX_CACHED_WIDTH ? OFFSETS : 1u;

// SAD of the query image starting at word `qbase` against the template at word `tbase`, offset
// o, reading the buffers (the path for rows wider than MAX_CACHED_WIDTH).
uint sad_at_offset(uint tbase, uint qbase, uint o) {
  uint sad = 0u;
  for (uint y = 0u; y < HEIGHT; ++y) {
    const uint row = y * WIDTH;
    if (PANORAMIC != 0u) {
      // query column c against template column (c + o) mod X, as two runs without a modulo
      for (uint c = 0u; c < WIDTH - o; ++c)
        sad += absdiff(query_pixel(qbase, row + c), template_pixel(tbase, row + c + o));
      for (uint c = WIDTH - o; c < WIDTH; ++c)
        sad += absdiff(query_pixel(qbase, row + c), template_pixel(tbase, row + c + o - WIDTH));
    } else {
      // query columns [S, X-S) against template columns [o, o + X - 2S)
      for (uint x = 0u; x < WIDTH - 2u * SHIFT; ++x)
        sad += absdiff(query_pixel(qbase, row + x + SHIFT), template_pixel(tbase, row + x + o));
    }
  }
  return sad;
}

// (best SAD, lowest offset reaching it) over every offset.
uvec2 best_over_offsets(uint tbase, uint qbase) {
  uvec2 best = uvec2(NO_MATCH, 0u);
  if (WIDTH > MAX_CACHED_WIDTH) {
    for (uint o = 0u; o <= LAST_OFFSET; o += STEP) {
      const uint sad = sad_at_offset(tbase, qbase, o);
      if (sad < best.x) best = uvec2(sad, o);  // strict: ties keep the lower offset
    }
    return best;
  }
  uint sads[SAD_SLOTS];
  uint trow[ROW_CACHE];
  uint qrow[ROW_CACHE];
  for (uint k = 0u; k < SAD_SLOTS; ++k) sads[k] = 0u;
  for (uint y = 0u; y < HEIGHT; ++y) {
    const uint row = y * WIDTH;
    for (uint i = 0u; i < ROW_CACHE; ++i) {
      trow[i] = template_pixel(tbase, row + i);
      qrow[i] = query_pixel(qbase, row + i);
    }
    for (uint k = 0u; k < SAD_SLOTS; ++k) {
      const uint o = k * STEP;
      uint sad = 0u;
      if (PANORAMIC != 0u) {
        // query column c against template column (c + o) mod X, as two runs without a modulo
        for (uint c = 0u; c < ROW_CACHE - o; ++c) sad += absdiff(qrow[c], trow[c + o]);
        for (uint c = ROW_CACHE - o; c < ROW_CACHE; ++c) sad += absdiff(qrow[c], trow[c + o - ROW_CACHE]);
      } else {
        // query columns [S, X-S) against template columns [o, o + X - 2S)
        for (uint x = 0u; x < ROW_CACHE - 2u * SHIFT; ++x) sad += absdiff(qrow[x + SHIFT], trow[x + o]);
      }
      sads[k] += sad;
    }
  }
  for (uint k = 0u; k < SAD_SLOTS; ++k)
    if (sads[k] < best.x) best = uvec2(sads[k], k * STEP);  // strict: ties keep the lower offset
  return best;
}
