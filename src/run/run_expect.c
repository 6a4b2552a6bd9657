/* Expectations: parsing, the window observer, evaluation (see run_expect.h). */
#include "run/run_expect.h"

#include "core/core_input.h"
#include "util/util_json.h"
#include "util/util_png.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <sys/stat.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const OPS[6] = {"<", "<=", ">", ">=", "==", "!="};

/* Windowed metrics: y.*, error.max, then per contact and saturation kind. */
enum { W_YMIN, W_YMAX, W_YMEAN, W_EMAX, W_TIME, W_COUNT, W_PEAK };

/* Time tolerance of a window's ends (s): samples sit on t = j dt, written
 * windows on round numbers. */
#define WIN_EPS 1e-9

static int fail(const LevModel *m, const LevExpect *x, char *err, size_t n, const char *fmt, ...)
{
    char what[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (x->line > 0)
        snprintf(err, n, "%s:%d: expect: '%s': %s", m->source, x->line, x->text, what);
    else
        snprintf(err, n, "--set expect: '%s': %s", x->text, what);
    return -1;
}

/* A golden image is read whole and decoded at load (libpng), so that a
 * non-PNG, a truncated one, an absurd size, a FIFO, /dev/zero or a folder is
 * refused before anything runs or is written (exit 2), not after. */
#define GOLDEN_MAX_BYTES (64u << 20)
#define GOLDEN_MAX_SIDE 16384

static int golden_check(const char *path, char *why, size_t n)
{
    size_t len;
    char e[512];
    unsigned char *png = (unsigned char *)lev_file_read_bounded(path, GOLDEN_MAX_BYTES, &len, e,
                                                                 sizeof e);
    if (!png) {
        snprintf(why, n, "cannot read the golden image (%.500s)", e);
        return -1;
    }
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    int rc = -1;
    if (len < 8 || png_sig_cmp(png, 0, 8) != 0) {
        snprintf(why, n, "%.400s: the golden image is not a PNG file", path);
    } else if (!png_image_begin_read_from_memory(&im, png, len)) {
        snprintf(why, n, "%.400s: the golden image is not a readable PNG: %s", path, im.message);
    } else if (im.width == 0 || im.height == 0 || im.width > GOLDEN_MAX_SIDE ||
               im.height > GOLDEN_MAX_SIDE) {
        snprintf(why, n, "%.400s: the golden image is %ux%u pixels; a frame is at most %dx%d", path,
                 im.width, im.height, GOLDEN_MAX_SIDE, GOLDEN_MAX_SIDE);
        png_image_free(&im);
    } else {
        im.format = PNG_FORMAT_RGBA;
        void *px = malloc(PNG_IMAGE_SIZE(im));
        if (!px) {
            snprintf(why, n, "%.400s: out of memory for the golden image", path);
            png_image_free(&im);
        } else if (!png_image_finish_read(&im, NULL, px, 0, NULL)) {
            snprintf(why, n, "%.400s: the golden image is damaged or truncated: %s", path, im.message);
        } else {
            rc = 0;
        }
        free(px);
    }
    free(png);
    return rc;
}

static const char *skip(const char *p)
{
    while (*p == ' ' || *p == '\t')
        p++;
    return p;
}

/* A word: letters, digits, '_', '.', '*' (metric names). */
static const char *word(const char *p, char *out, size_t size)
{
    size_t k = 0;
    while (*p && (isalnum((unsigned char)*p) || *p == '_' || *p == '.' || *p == '-')) {
        if (k + 1 < size)
            out[k++] = *p;
        p++;
    }
    out[k] = '\0';
    return p;
}

static const char *number(const char *p, double *x)
{
    char *end;
    *x = strtod(p, &end);
    if (end == p || !isfinite(*x))
        return NULL;
    /* "0x10", "inf" and friends are not the numbers a test writes */
    for (const char *q = p; q < end; q++)
        if (!(isdigit((unsigned char)*q) || strchr("+-.eE", *q)))
            return NULL;
    return end;
}

static const char *op(const char *p, int *o)
{
    /* two-character operators first */
    static const int order[6] = {1, 3, 4, 5, 0, 2};   /* <=, >=, ==, !=, <, > */
    for (int j = 0; j < 6; j++) {
        const char *s = OPS[order[j]];
        size_t n = strlen(s);
        if (!strncmp(p, s, n)) {
            *o = order[j];
            return p + n;
        }
    }
    return NULL;
}

static int window_metric(const char *name, int *wm, int *wk)
{
    static const char *const Y[4] = {"y.min", "y.max", "y.mean", "error.max"};
    for (int i = 0; i < 4; i++)
        if (!strcmp(name, Y[i])) {
            *wm = i;
            *wk = 0;
            return 0;
        }
    static const char *const K[5] = {"grille", "wall", "cap", "voltage", "current"};
    for (int k = 0; k < 5; k++) {
        char b[64];
        const char *sect = k < 3 ? "contact" : "saturated";
        const char *f[3] = {"time", "count", "peak_penetration"};
        for (int j = 0; j < (k < 3 ? 3 : 2); j++) {
            snprintf(b, sizeof b, "%s.%s.%s", sect, K[k], f[j]);
            if (!strcmp(name, b)) {
                *wm = W_TIME + j;
                *wk = k;
                return 0;
            }
        }
    }
    return -1;
}

/* The scene's folder ("" for the current one). */
static void scene_dir(const LevModel *m, char *dir, size_t size)
{
    const char *slash = strrchr(m->source, '/');
    if (!slash)
        dir[0] = '\0';
    else
        snprintf(dir, size, "%.*s/", (int)(slash - m->source), m->source);
}

static int parse_one(const LevModel *m, LevExpect *x, char *err, size_t n)
{
    const char *p = skip(x->text);
    char w[96];
    const char *q = word(p, w, sizeof w);
    if (!strcmp(w, "snapshot")) {
        x->kind = LEV_EX_SNAPSHOT;
        p = number(skip(q), &x->snap_t);
        if (!p)
            return fail(m, x, err, n, "expected snapshot T matches FILE.png psnr >= DB (T in s)");
        if (x->snap_t < 0 || x->snap_t > m->duration)
            return fail(m, x, err, n, "T = %g s is outside the run [0, %g s]", x->snap_t,
                        m->duration);
        p = skip(p);
        if (strncmp(p, "matches", 7) != 0 || (p[7] && !isspace((unsigned char)p[7])))
            return fail(m, x, err, n, "expected 'matches' after the time");
        p = skip(p + 7);
        size_t len = strcspn(p, " \t");
        if (len == 0)
            return fail(m, x, err, n, "expected a PNG file after 'matches'");
        char dir[4096] = "";
        if (x->line > 0 && p[0] != '/')
            scene_dir(m, dir, sizeof dir);
        if ((size_t)snprintf(x->golden, sizeof x->golden, "%s%.*s", dir, (int)len, p) >=
            sizeof x->golden)
            return fail(m, x, err, n, "file name too long");
        p = skip(p + len);
        if (strncmp(p, "psnr", 4) != 0)
            return fail(m, x, err, n, "expected 'psnr >= DB' after the file");
        p = skip(p + 4);
        if (strncmp(p, ">=", 2) != 0)
            return fail(m, x, err, n, "expected 'psnr >= DB' (the only comparison of images)");
        x->op = 3;
        p = number(skip(p + 2), &x->rhs);
        if (!p)
            return fail(m, x, err, n, "expected a number of dB after 'psnr >='");
        if (*skip(p))
            return fail(m, x, err, n, "unexpected '%s' at the end", skip(p));
        char why[600];
        if (golden_check(x->golden, why, sizeof why) != 0)
            return fail(m, x, err, n, "%s", why);
        return 0;
    }
    if (!w[0])
        return fail(m, x, err, n, "expected METRIC OP NUMBER, METRIC over [T0, T1] OP NUMBER "
                                  "or snapshot T matches FILE.png psnr >= DB");
    snprintf(x->metric, sizeof x->metric, "%s", w);
    p = skip(q);
    if (!strncmp(p, "over", 4) && !isalnum((unsigned char)p[4])) {
        x->kind = LEV_EX_WINDOW;
        if (window_metric(w, &x->wmetric, &x->wkind) != 0)
            return fail(m, x, err, n, "'%s' has no window (windowed: y.min, y.max, y.mean, "
                                      "error.max, contact.K.time|count|peak_penetration, "
                                      "saturated.K.time|count)", w);
        if (x->wmetric == W_EMAX && !lev_input_is_closed_loop(&m->input))
            return fail(m, x, err, n, "error.max needs a setpoint (a closed-loop input)");
        p = skip(p + 4);
        const char *a = *p == '[' ? number(skip(p + 1), &x->t0) : NULL;
        a = a && *skip(a) == ',' ? number(skip(skip(a) + 1), &x->t1) : NULL;
        if (!a || *skip(a) != ']')
            return fail(m, x, err, n, "expected a window [T0, T1] in seconds after 'over'");
        if (!(x->t0 >= 0 && x->t1 >= x->t0))
            return fail(m, x, err, n, "the window [%g, %g] must have 0 <= T0 <= T1", x->t0, x->t1);
        if (x->t0 > m->duration)
            return fail(m, x, err, n, "the window starts after the run ends (%g s)", m->duration);
        if (x->t1 > m->duration + WIN_EPS)
            return fail(m, x, err, n, "the window [%g, %g] ends after the run (duration %g s)",
                        x->t0, x->t1, m->duration);
        p = skip(skip(a) + 1);
    } else {
        x->kind = LEV_EX_METRIC;
        char why[512];
        if (!lev_summary_metric_valid(m, w, why, sizeof why))
            return fail(m, x, err, n, "%s", why);
    }
    const char *r = op(p, &x->op);
    if (!r)
        return fail(m, x, err, n, "expected one of <, <=, >, >=, ==, != after '%s'", w);
    p = number(skip(r), &x->rhs);
    if (!p)
        return fail(m, x, err, n, "expected a number after '%s'", OPS[x->op]);
    if (*skip(p))
        return fail(m, x, err, n, "unexpected '%s' at the end", skip(p));
    return 0;
}

int lev_expect_parse(const LevModel *m, LevExpectSet *set, char *err, size_t err_size)
{
    memset(set, 0, sizeof *set);
    set->dt = m->dt;
    if (m->expect.n == 0)
        return 0;
    set->e = calloc((size_t)m->expect.n, sizeof *set->e);
    if (!set->e) {
        snprintf(err, err_size, "%s: expect: out of memory", m->source);
        return -1;
    }
    set->n = m->expect.n;
    for (int i = 0; i < set->n; i++) {
        LevExpect *x = &set->e[i];
        x->text = m->expect.text[i];
        x->line = m->expect.line[i];
        x->min = INFINITY;
        x->max = -INFINITY;
        x->first = true;
        x->value = NAN;
        if (parse_one(m, x, err, err_size) != 0) {
            lev_expect_free(set);
            return -1;
        }
        set->n_windows += x->kind == LEV_EX_WINDOW;
        set->n_snapshots += x->kind == LEV_EX_SNAPSHOT;
    }
    return 0;
}

void lev_expect_cleanup(LevExpectSet *set)
{
    for (int i = 0; i < set->n; i++)
        if (set->e[i].shot[0]) {
            unlink(set->e[i].shot);
            set->e[i].shot[0] = '\0';
        }
}

void lev_expect_free(LevExpectSet *set)
{
    if (set->e)
        lev_expect_cleanup(set);
    free(set->e);
    memset(set, 0, sizeof *set);
}

int lev_expect_snapshot_files(LevExpectSet *set, char *err, size_t err_size)
{
    const char *tmp = getenv("TMPDIR");
    if (!tmp || !*tmp)
        tmp = "/tmp";
    for (int i = 0; i < set->n; i++) {
        LevExpect *x = &set->e[i];
        if (x->kind != LEV_EX_SNAPSHOT)
            continue;
        snprintf(x->shot, sizeof x->shot, "%s/levitator-expect-XXXXXX.png", tmp);
        int fd = mkstemps(x->shot, 4);
        if (fd >= 0)
            fcntl(fd, F_SETFD, FD_CLOEXEC);   /* not into an external controller */
        if (fd < 0) {
            snprintf(err, err_size, "%s: cannot create a temporary file for a snapshot", tmp);
            x->shot[0] = '\0';
            lev_expect_cleanup(set);
            return -1;
        }
        close(fd);
    }
    return 0;
}

int lev_expect_observe(void *ctx, const LevSample *s, char *err, size_t err_size)
{
    (void)err; (void)err_size;
    LevExpectSet *set = ctx;
    bool on[5] = {(s->contacts & LEV_CONTACT_GRILLE) != 0, (s->contacts & LEV_CONTACT_WALL) != 0,
                  (s->contacts & LEV_CONTACT_CAP) != 0, s->sat_voltage, s->sat_current};
    for (int i = 0; i < set->n; i++) {
        LevExpect *x = &set->e[i];
        if (x->kind != LEV_EX_WINDOW)
            continue;
        bool first_of_run = x->first;
        x->first = false;
        bool in = s->t >= x->t0 - WIN_EPS && s->t <= x->t1 + WIN_EPS;
        bool k_on = on[x->wkind];
        if (in) {
            double y = s->y;
            x->n++;
            x->sum += y;
            if (y < x->min) x->min = y;
            if (y > x->max) x->max = y;
            double e = fabs(y - s->setpoint);
            if (isfinite(e) && e > x->emax) x->emax = e;
            if (k_on) {
                /* the events' rules: a sample stands for the step that ended at
                 * its time (none before t = 0); an event counts in a window it
                 * overlaps: begun inside, or already on at the window's start */
                if (!first_of_run)
                    x->time += set->dt;
                if (!x->prev_on || x->n == 1)
                    x->count++;
                if (x->wkind < 3 && s->depth[x->wkind] > x->peak)
                    x->peak = s->depth[x->wkind];
            }
        }
        x->prev_on = k_on;
    }
    return 0;
}

static bool compare(double v, int o, double r)
{
    if (isnan(v))
        return false;
    switch (o) {
    case 0: return v < r;
    case 1: return v <= r;
    case 2: return v > r;
    case 3: return v >= r;
    case 4: return v == r;
    default: return v != r;
    }
}

static double window_value(const LevExpect *x)
{
    if (x->n == 0)
        return NAN;   /* no sample in the window (a run cut short) */
    switch (x->wmetric) {
    case W_YMIN: return x->min;
    case W_YMAX: return x->max;
    case W_YMEAN: return x->sum / (double)x->n;
    case W_EMAX: return x->emax;
    case W_TIME: return x->time;
    case W_COUNT: return (double)x->count;
    default: return x->peak;
    }
}

static double snapshot_psnr(const LevExpect *x)
{
    char e[512];
    uint8_t *a = NULL, *b = NULL;
    int aw, ah, bw, bh;
    double psnr = NAN;
    if (lev_png_read(x->shot, &a, &aw, &ah, e, sizeof e) != 0 ||
        lev_png_read(x->golden, &b, &bw, &bh, e, sizeof e) != 0)
        fprintf(stderr, "levitator: %s\n", e);
    else if (aw != bw || ah != bh)
        fprintf(stderr, "levitator: %s is %dx%d, the frame %dx%d\n", x->golden, bw, bh, aw, ah);
    else
        psnr = lev_psnr(a, b, (size_t)aw * (size_t)ah, NULL);
    free(a);
    free(b);
    return psnr;
}

/* A snapshot expectation failed: keep the rendered frame and its difference
 * from the golden (|a - b| x 8, as imgdiff --diff) where the user looks for
 * them, beside the golden as jest-image-snapshot does:
 * GOLDEN_DIR/__diff_output__/NAME-actual.png and NAME-diff.png (the folder
 * made when missing).  Their names go into the message and the JUnit entry;
 * a frame that cannot be kept is said on stderr and the run's verdict stays. */
static void keep_failed_snapshot(LevExpect *x)
{
    x->kept_frame[0] = x->kept_diff[0] = '\0';
    char e[512], dir[4200], name[1024];
    uint8_t *a = NULL, *b = NULL;
    int aw, ah, bw = -1, bh = -1;
    if (lev_png_read(x->shot, &a, &aw, &ah, e, sizeof e) != 0) {
        fprintf(stderr, "levitator: the failed snapshot's frame is lost: %s\n", e);
        return;
    }
    if (lev_png_read(x->golden, &b, &bw, &bh, e, sizeof e) != 0)
        b = NULL;   /* a missing golden: the frame alone */
    const char *slash = strrchr(x->golden, '/');
    const char *base = slash ? slash + 1 : x->golden;
    size_t bl = strlen(base);
    if (bl > 4 && !strcmp(base + bl - 4, ".png"))
        bl -= 4;
    snprintf(name, sizeof name, "%.*s", (int)(bl < 1000 ? bl : 1000), base);
    snprintf(dir, sizeof dir, "%.*s__diff_output__", slash ? (int)(slash - x->golden + 1) : 0,
             x->golden);
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "levitator: %s: cannot keep the failed snapshot: %s\n", dir, strerror(errno));
        free(a);
        free(b);
        return;
    }
    snprintf(x->kept_frame, sizeof x->kept_frame, "%s/%s-actual.png", dir, name);
    if (lev_png_write(x->kept_frame, a, aw, ah, e, sizeof e) != 0) {
        fprintf(stderr, "levitator: %s\n", e);
        x->kept_frame[0] = '\0';
    }
    if (b && aw == bw && ah == bh) {
        size_t n = (size_t)aw * (size_t)ah;
        uint8_t *d = malloc(n * 4);
        for (size_t i = 0; d && i < n; i++) {
            for (int c = 0; c < 3; c++) {
                int v = abs((int)a[4 * i + c] - (int)b[4 * i + c]) * 8;
                d[4 * i + c] = (uint8_t)(v > 255 ? 255 : v);
            }
            d[4 * i + 3] = 255;
        }
        snprintf(x->kept_diff, sizeof x->kept_diff, "%s/%s-diff.png", dir, name);
        if (!d || lev_png_write(x->kept_diff, d, aw, ah, e, sizeof e) != 0) {
            fprintf(stderr, "levitator: %s\n", d ? e : "out of memory");
            x->kept_diff[0] = '\0';
        }
        free(d);
    }
    free(a);
    free(b);
}

int lev_expect_evaluate(LevExpectSet *set, const LevSummary *s)
{
    int failed = 0;
    for (int i = 0; i < set->n; i++) {
        LevExpect *x = &set->e[i];
        bool known;
        switch (x->kind) {
        case LEV_EX_METRIC: x->value = lev_summary_metric(s, x->metric, &known); break;
        case LEV_EX_WINDOW: x->value = window_value(x); break;
        case LEV_EX_SNAPSHOT: x->value = snapshot_psnr(x); break;
        }
        x->ok = compare(x->value, x->op, x->rhs);
        failed += !x->ok;
        if (!x->ok && x->kind == LEV_EX_SNAPSHOT && x->shot[0])
            keep_failed_snapshot(x);
    }
    lev_expect_cleanup(set);
    return failed;
}
