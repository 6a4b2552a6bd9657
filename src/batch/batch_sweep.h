/* levitator — a sweep file (docs/design.md, Interface contract): one scene
 * and the overrides that make its cases.
 *
 *   scene: wall_contact.yaml        # relative to the sweep file
 *   set: {duration: 20}             # fixed overrides (optional)
 *   grid:                           # cartesian product, file order, the last fastest
 *     disturbance.force_std: [0.0, 0.004, 0.008]
 *   seeds: [1, 2, 3]                # or {from: 1, count: 100}; innermost
 *   samples: {count: 200, seed: 1, keys: {sphere.mass: {uniform: [0.0018, 0.0022]}}}
 *   outputs: [csv, events, video, snapshot]   # per case, besides the summary
 *   snapshot: 1.5                   # s, the time of the snapshot output
 *   report: {metrics: [y.max, contact.wall.time]}
 *
 * Case k = ((grid index) x samples + sample) x seeds + seed index, so cases
 * are numbered 0..N-1 with the seeds innermost, then the samples, then the
 * grid (its last key fastest).  The Monte Carlo values are drawn once, at
 * load time, from GSL's MT19937 seeded with samples.seed, sample by sample
 * and key by key in file order: a case's values do not depend on which cases
 * run, nor where.  A case is the scene loaded with, in order, the `set`
 * overrides, the grid values as written, the sample values (%.17g) and
 * seed=S: exactly `levitator run SCENE --set ...` of those overrides. */
#ifndef LEV_BATCH_SWEEP_H
#define LEV_BATCH_SWEEP_H

#include <stdbool.h>
#include <stddef.h>

#define LEV_SWEEP_MAX_KEYS 32

typedef struct LevSweepAxis {
    char key[128];
    int line;
    char **values;              /* YAML scalars as written */
    int n;
} LevSweepAxis;

typedef struct LevSweepSample {
    char key[128];
    int line;
    int dist;                   /* 0 uniform [a, b), 1 normal (mean a, std b) */
    double a, b;
} LevSweepSample;

typedef struct LevSweep {
    char path[4096];            /* the sweep file as given */
    char scene[4096];           /* the scene, relative to the current directory */
    char **set;                 /* "KEY=VALUE" fixed overrides */
    int *set_line;
    int n_set;
    int scene_line;
    LevSweepAxis grid[LEV_SWEEP_MAX_KEYS];
    int n_grid;
    bool has_seeds;
    unsigned long long *seeds;
    unsigned long long seeds_from;   /* seeds: {from: S, count: N} */
    long n_seeds;               /* 1 when has_seeds is false */
    LevSweepSample sample[LEV_SWEEP_MAX_KEYS];
    int n_sample_keys;
    long n_samples;             /* 1 when there are no samples */
    unsigned long samples_seed;
    double *sample_values;      /* n_samples x n_sample_keys */
    /* applies_to (set:, samples:): plant (a physical parameter changes the
     * plant and not the controllers' design model: --set plant.KEY) or both */
    bool set_plant;             /* set: default both */
    bool samples_both;          /* samples: default plant */
    bool out_csv, out_events, out_video, out_snapshot;
    double snapshot_t;          /* s */
    int snapshot_line;
    char **report_metrics;
    int n_report_metrics;
    long n_grid_points;
    long n_cases;
} LevSweep;

/* Load and check a sweep file: the keys, and every grid value and sample key
 * against the scene (each loaded once with it).  0, or -1 with err
 * "SWEEP:LINE: KEY: what is wrong". */
int  lev_sweep_load(const char *path, LevSweep *sw, char *err, size_t err_size);
void lev_sweep_free(LevSweep *sw);

/* The overrides of case k (0 <= k < n_cases): malloc'd strings into ov[] (room
 * for lev_sweep_n_overrides), returns how many; -1 when out of memory.
 * lev_sweep_free_overrides releases them. */
int  lev_sweep_n_overrides(const LevSweep *sw);
int  lev_sweep_overrides(const LevSweep *sw, long k, char **ov);
void lev_sweep_free_overrides(char **ov, int n);

/* The varied parameters of case k: keys and values as written (grid) or
 * %.17g (samples), into key[] / text[] (room for n_grid + n_sample_keys;
 * text points into buf).  Returns how many.  *seed: the case's seed when the
 * sweep has seeds. */
int  lev_sweep_params(const LevSweep *sw, long k, const char **key, const char **text,
                      char *buf, size_t buf_size, unsigned long long *seed);

#endif
