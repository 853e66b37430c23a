/* rf_mlt.h: Markov chains over IBPT's primary samples, shared by the OpenCL kernels
 * (kernels/rf_mlt.cl), the native device and the tests (docs/estimators.md, section "MLT").
 *
 * A chain state is a vector of primary samples in [0,1): the camera path's dimensions, then
 * the light path's, then one that chooses the strategy (MMLT). The path code of rf_pt.h and
 * rf_lt.h reads it through an RfSampler, exactly as it reads the Sobol sequence, so the
 * estimator (its strategies and MIS weights) is IBPT's, not a copy.
 *
 * - PSSMLT (Kelemen et al. 2002): a state is one IBPT sample, its camera path and its light
 *   path; its records are the camera record and one per light vertex (1 + max_depth), its
 *   scalar contribution I the luminance of their sum.
 * - MMLT (Hachisuka et al. 2014): a state also has a path length k (fixed for its chain, chosen
 *   by the bootstrap, as pbrt-v3 does) and one of the n_k strategies of that length (the last
 *   primary sample); its one record is that strategy's MIS-weighted contribution times n_k.
 *
 * Each step proposes a state (a large step: fresh uniform samples with probability
 * large_step; else Kelemen's small step on every sample), accepts it with probability
 * a = min(1, I'/I), and writes the records of both states with their expected-value weights,
 * combined with the large steps as uniform samples (equation MLT.3: (1 - a) / (I/b + p) and
 * (a + [large]) / (I'/b + p)), so a rejected proposal still contributes.
 * Random numbers come from a hash of (seed, chain, step, use): a counter-based generator,
 * the same image for the same seed on the same device.
 */
#ifndef RF_MLT_H
#define RF_MLT_H
#include "rf_lt.h"
#include "rf_pt.h"
#include "rf_rng.h"

/* The chain state and its records are sized by the path length: longer paths are refused
   (render/markov.cpp says so before rendering). */
#define RF_MLT_MAX_DEPTH 32
/* Kelemen's small step: offsets between s1 and s2, exponentially distributed in between. */
#define RF_MLT_SMALL_STEP_MIN (1.0f / 1024.0f)
#define RF_MLT_SMALL_STEP_MAX (1.0f / 64.0f)
#define RF_MLT_SMALL_STEP_LOG_RATIO 2.7725887f /* ln(s2 / s1) = ln 16, folded: OpenCL C keeps a log call */
/* Salts that keep the generator's streams apart. */
#define RF_MLT_SEED_SALT 0x4d4c54u        /* mutations */
#define RF_MLT_TECHNIQUE_SALT 0x54454348u /* the bootstrap's strategy sample */
/* The first bootstrap sample index: its own block of 2^32 Sobol indices (independently
   scrambled, rf_sobol.h), so no other sample of a render replays its points. */
#define RF_MLT_BOOTSTRAP_INDEX_BASE ((rf_u64)1 << 40)

RF_FN uint mlt_camera_dims(int max_depth) { return RF_PT_FIRST_DIM + RF_PT_DIMS_PER_BOUNCE * (uint)max_depth; }
RF_FN uint mlt_light_dims(int max_depth) { return RF_LT_FIRST_BOUNCE_DIM + RF_LT_DIMS_PER_BOUNCE * (uint)max_depth; }
/* [camera | light | strategy] */
RF_FN uint mlt_dims(int max_depth) { return mlt_camera_dims(max_depth) + mlt_light_dims(max_depth) + 1u; }
RF_FN uint mlt_state_records(int mmlt, int max_depth) { return mmlt ? 1u : 1u + (uint)max_depth; }
/* The strategies of IBPT for paths of k segments: (a) and (c); from 2 segments on also (b). */
RF_FN int mlt_strategies(int k) { return k == 1 ? 2 : 3; }

/* The random number of use `use` in step `step` of chain `chain`, in [0,1): the step's key
   (three hashes, once per step) combined with the use (one hash per number). Uses 0..dims-1
   are the samples' mutations; then the large-step choice and the acceptance. */
RF_FN uint mlt_step_key(uint seed, uint chain, rf_u64 step) {
  /* the seed is hashed before a counter is combined with it: hash_combine(s, i) over a run of
     i for seeds that differ in a few low bits covers nearly the same set of values, which made
     renders with seeds 1, 2, 3 permutations of each other's chains */
  uint h = hash_combine(hash_combine(hash_u32(seed ^ RF_MLT_SEED_SALT), chain), (uint)(step & 0xFFFFFFFFu));
  return hash_combine(h, (uint)(step >> 32));
}
RF_FN float mlt_random_at(uint key, uint use) { return u32_to_unit_float(hash_combine(key, use)); }
RF_FN float mlt_random(uint seed, uint chain, rf_u64 step, uint use) {
  return mlt_random_at(mlt_step_key(seed, chain, step), use);
}
#define RF_MLT_USE_LARGE(dims) (dims)
#define RF_MLT_USE_ACCEPT(dims) ((dims) + 1u)

/* Kelemen's small step (equation MLT.1): u moves by dv = s2 exp(-ln(s2/s1) r) up or down (half
   of `r` each, the rest of it for r), wrapped onto [0,1). Symmetric: u -> v and v -> u have the
   same density, so the acceptance needs no proposal ratio. */
RF_FN float mlt_perturb(float u, float r) {
  int up = r < 0.5f;
  float r2 = up ? 2.0f * r : 2.0f * r - 1.0f;
  float dv = RF_MLT_SMALL_STEP_MAX * exp(-RF_MLT_SMALL_STEP_LOG_RATIO * r2);
  float v = up ? u + dv : u - dv;
  if (v < 0.0f) v += 1.0f;
  if (v >= 1.0f) v -= 1.0f;
  /* rounding can land on 1.0 itself (u - dv + 1 for a tiny negative): the circle's 0 */
  return v >= 0.0f && v < 1.0f ? v : 0.0f;
}

/* Acceptance probability of a proposal of contribution `proposed` from a state of `current`
   (equation MLT.2). */
RF_FN float mlt_acceptance(float current, float proposed) {
  if (!(current > 0.0f)) return 1.0f;
  return fmin(1.0f, proposed / current);
}

/* A record's color times w; zero weights and empty slots give the empty record. */
RF_FN float4 record_scaled(float4 r, float w) {
  if (record_bits(r) == RF_RECORD_EMPTY_BITS || !(w > 0.0f)) return record_empty();
  return make_float4(r.x * w, r.y * w, r.z * w, r.w);
}

/* What a chain kernel needs of the render besides its own parameters. */
typedef struct {
  int max_depth, rr_depth, hide_emitters;
} RfChainRender;
RF_FN RfChainRender mlt_chain_render(RfBatchParams bp) {
  RfChainRender r;
  r.max_depth = bp.max_depth;
  r.rr_depth = bp.rr_depth;
  r.hide_emitters = bp.hide_emitters;
  return r;
}

/* The records of one state (mlt_state_records of them, written to `recs`) and its scalar
   contribution I: the luminance of the sum of its records. A state with a non-finite record
   contributes nothing (I = 0, its records empty), so no chain ever rests on one.
   `depth` is the state's path length (MMLT; 0 for PSSMLT). */
RF_FN float mlt_evaluate(const RfSceneView* sc, const RfCamera* cam, RfChainRender r, RfSampler cs, RfSampler ls,
                         float u_strategy, int mmlt, int depth, RF_GLOBAL float4* recs) {
  uint n = mlt_state_records(mmlt, r.max_depth);
  float2 pos = make_float2(sampler_get(&cs, 0u) * (float)cam->width, sampler_get(&cs, 1u) * (float)cam->height);
  RfLightPath st;
  if (!mmlt) {
    recs[0] = pt_path_at(sc, cam, pos, &cs, r.max_depth, r.rr_depth, 1, r.hide_emitters, 0);
    recs[1] = lt_start_with(sc, cam, ls, 1, r.max_depth, r.hide_emitters, 0, &st);
    for (uint b = 1u; b < (uint)r.max_depth; ++b)
      recs[1u + b] =
          st.alive ? lt_bounce_with(sc, cam, ls, 1, r.max_depth, r.rr_depth, r.hide_emitters, 0, &st) : record_empty();
  } else {
    /* one strategy of paths of `depth` segments: the subpaths end there (max_depth = k) */
    int nk = mlt_strategies(depth);
    int si = (int)(u_strategy * (float)nk);
    if (si > nk - 1) si = nk - 1;
    int strategy = si == 0 ? RF_STRATEGY_EMISSION : (si == nk - 1 ? RF_STRATEGY_LIGHT : RF_STRATEGY_NEE);
    int only = RF_ONLY(depth, strategy);
    float4 rec = record_empty();
    if (strategy != RF_STRATEGY_LIGHT) {
      rec = pt_path_at(sc, cam, pos, &cs, depth, r.rr_depth, 1, r.hide_emitters, only);
    } else {
      rec = lt_start_with(sc, cam, ls, 1, depth, r.hide_emitters, only, &st);
      while (st.alive && record_bits(rec) == RF_RECORD_EMPTY_BITS)
        rec = lt_bounce_with(sc, cam, ls, 1, depth, r.rr_depth, r.hide_emitters, only, &st);
    }
    recs[0] = record_scaled(rec, (float)nk);
  }
  float3 sum = f3_splat(0.0f);
  int finite = 1;
  for (uint k = 0u; k < n; ++k) {
    float4 q = recs[k];
    if (record_bits(q) == RF_RECORD_EMPTY_BITS) continue;
    if (!record_addable(q, cam->width, cam->height)) finite = 0;
    sum += make_float3(q.x, q.y, q.z);
  }
  float I = luminance(sum);
  if (finite && I > 0.0f && isfinite_f(I)) return I;
  for (uint k = 0u; k < n; ++k) recs[k] = record_empty();
  return 0.0f;
}

/* Item `item` of the bootstrap: Sobol sample index_base + item (PSSMLT), or that of
   item / max_depth with path length item % max_depth + 1 (MMLT). Returns its I; `scratch`
   holds its records. */
RF_FN rf_u64 mlt_bootstrap_index(const RfChainParams* cp, int max_depth, rf_u64 item) {
  return cp->index_base + (cp->mmlt ? item / (rf_u64)max_depth : item);
}
RF_FN int mlt_bootstrap_depth(const RfChainParams* cp, int max_depth, rf_u64 item) {
  return cp->mmlt ? (int)(item % (rf_u64)max_depth) + 1 : 0;
}
RF_FN float mlt_bootstrap_strategy(uint seed, rf_u64 index) {
  return u32_to_unit_float(hash_combine(
      hash_combine(hash_u32(seed ^ RF_MLT_TECHNIQUE_SALT), (uint)(index & 0xFFFFFFFFu)), (uint)(index >> 32)));
}
RF_FN float mlt_bootstrap_item(const RfSceneView* sc, const RfCamera* cam, RfChainRender r, uint seed,
                               const RfChainParams* cp, rf_u64 item, RF_GLOBAL float4* scratch) {
  rf_u64 index = mlt_bootstrap_index(cp, r.max_depth, item);
  RfSampler cs = scene_sampler(sc, index, seed, RF_PT_FIRST_DIM);
  RfSampler ls = lt_sampler(sc, index, seed);
  return mlt_evaluate(sc, cam, r, cs, ls, mlt_bootstrap_strategy(seed, index), cp->mmlt,
                      mlt_bootstrap_depth(cp, r.max_depth, item), scratch);
}

/* Starts chain c at bootstrap sample `index`: its primary samples are that sample's Sobol
   values (so its I is the bootstrap's), its acceptance counters zero. */
RF_FN void mlt_start_chain(const RfSceneView* sc, const RfCamera* cam, RfChainRender r, uint seed,
                           const RfChainParams* cp, uint c, rf_u64 index, int depth, RF_GLOBAL float* pss,
                           RF_GLOBAL float4* recs, RF_GLOBAL float* value, RF_GLOBAL uint* counters) {
  RF_GLOBAL float* u = pss + (rf_u64)c * cp->dims;
  uint nc = mlt_camera_dims(r.max_depth), nl = mlt_light_dims(r.max_depth);
  RfSampler cs = scene_sampler(sc, index, seed, RF_PT_FIRST_DIM), ls = lt_sampler(sc, index, seed);
  for (uint d = 0u; d < nc; ++d) u[d] = sampler_get(&cs, d);
  for (uint d = 0u; d < nl; ++d) u[nc + d] = sampler_get(&ls, d);
  u[nc + nl] = mlt_bootstrap_strategy(seed, index);
  value[c] = mlt_evaluate(sc, cam, r, sampler_make_pss(u, RF_PT_FIRST_DIM), sampler_make_pss(u + nc, 0u), u[nc + nl],
                          cp->mmlt, depth, recs + (rf_u64)c * cp->records);
  for (int k = 0; k < 4; ++k) counters[4u * c + (uint)k] = 0u;
}

/* Whether dimension d of a state laid out as [camera nc | light nl | strategy] is read by paths
   that use the first uc camera and ul light dimensions. */
RF_FN int mlt_dim_read(uint d, uint nc, uint nl, uint uc, uint ul) {
  return d < uc || (d >= nc && d < nc + ul) || d >= nc + nl;
}

/* Step `step` of chain c (equations MLT.1-MLT.3): proposes, evaluates, writes the 2 x records
   weighted records of the current and the proposed state to o[0 .. 2 records), accepts or not.
   counters[4c ...]: large steps proposed, accepted, small steps proposed, accepted. */
RF_FN void mlt_step_chain(const RfSceneView* sc, const RfCamera* cam, RfChainRender r, uint seed,
                          const RfChainParams* cp, uint c, rf_u64 step, RF_GLOBAL float* pss_cur,
                          RF_GLOBAL float* pss_prop, RF_GLOBAL float4* recs_cur, RF_GLOBAL float4* recs_prop,
                          RF_GLOBAL float* value, RF_GLOBAL const int* depth, RF_GLOBAL uint* counters,
                          RF_GLOBAL float4* o) {
  uint dims = cp->dims, n = cp->records;
  RF_GLOBAL float* cur = pss_cur + (rf_u64)c * dims;
  RF_GLOBAL float* prop = pss_prop + (rf_u64)c * dims;
  RF_GLOBAL float4* rc = recs_cur + (rf_u64)c * n;
  RF_GLOBAL float4* rp = recs_prop + (rf_u64)c * n;
  uint key = mlt_step_key(seed, c, step);
  int large = mlt_random_at(key, RF_MLT_USE_LARGE(dims)) < cp->large_step;
  uint nc = mlt_camera_dims(r.max_depth), nl = mlt_light_dims(r.max_depth);
  /* An MMLT chain keeps its path length k for life, so its paths never read the camera and
     light dimensions past k's: they are neither mutated nor copied (the same image, fewer random
     numbers: 97 of them per step at depth 6, 41 for a chain of length 2). */
  uint uc = cp->mmlt ? mlt_camera_dims(depth[c]) : nc, ul = cp->mmlt ? mlt_light_dims(depth[c]) : nl;
  for (uint d = 0u; d < dims; ++d) {
    if (!mlt_dim_read(d, nc, nl, uc, ul)) continue;
    float x = mlt_random_at(key, d);
    prop[d] = large ? x : mlt_perturb(cur[d], x);
  }
  float Ip = mlt_evaluate(sc, cam, r, sampler_make_pss(prop, RF_PT_FIRST_DIM), sampler_make_pss(prop + nc, 0u),
                          prop[nc + nl], cp->mmlt, depth[c], rp);
  float Ic = value[c];
  float a = mlt_acceptance(Ic, Ip);
  /* equation MLT.3: the chain's expected values, combined with the large steps as
     independent uniform samples (Kelemen et al. 2002, section 4) */
  int k = depth[c];
  float S = cp->scale[k], P = cp->large_density[k];
  float wc = Ic + P > 0.0f ? (1.0f - a) * S / (Ic + P) : 0.0f;
  float wp = Ip + P > 0.0f ? (a + (large ? 1.0f : 0.0f)) * S / (Ip + P) : 0.0f;
  for (uint k = 0u; k < n; ++k) {
    o[k] = record_scaled(rc[k], wc);
    o[n + k] = record_scaled(rp[k], wp);
  }
  uint kind = large ? 0u : 2u;
  counters[4u * c + kind] += 1u;
  if (mlt_random_at(key, RF_MLT_USE_ACCEPT(dims)) < a) {
    for (uint d = 0u; d < dims; ++d)
      if (mlt_dim_read(d, nc, nl, uc, ul)) cur[d] = prop[d];
    for (uint k = 0u; k < n; ++k) rc[k] = rp[k];
    value[c] = Ip;
    counters[4u * c + kind + 1u] += 1u;
  }
}

/* The pass of chain c: steps cp->step .. cp->step + cp->steps - 1, the records of its j-th at
   out[2 records (c steps + j) ...] (a chain's steps side by side: they land near each other in
   the image). The image does not depend on how the steps are split into passes. */
RF_FN void mlt_run_chain(const RfSceneView* sc, const RfCamera* cam, RfChainRender r, uint seed,
                         const RfChainParams* cp, uint c, RF_GLOBAL float* pss_cur, RF_GLOBAL float* pss_prop,
                         RF_GLOBAL float4* recs_cur, RF_GLOBAL float4* recs_prop, RF_GLOBAL float* value,
                         RF_GLOBAL const int* depth, RF_GLOBAL uint* counters, RF_GLOBAL float4* out) {
  rf_u64 per_step = 2u * (rf_u64)cp->records;
  for (uint j = 0u; j < cp->steps; ++j)
    mlt_step_chain(sc, cam, r, seed, cp, c, cp->step + j, pss_cur, pss_prop, recs_cur, recs_prop, value, depth,
                   counters, out + ((rf_u64)c * cp->steps + j) * per_step);
}

#endif
