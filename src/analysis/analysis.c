/* Linear analysis of the levitator: transfer function, poles and zeros, ranks,
 * margins, Bode and root-locus data, exact zero-order-hold discretisation.
 * Linear algebra, roots and the matrix exponential come from GSL. */
#include "levitator/analysis.h"
#include "core/core_gsl.h"
#include "core/core_zoh.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_poly.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_vector.h>

#define N 4                 /* states */
#define ROUND_TOL (1024.0 * DBL_EPSILON) /* relative to the bound of each coefficient */
#define RANK_TOL 1e-9       /* relative singular-value threshold after equilibration */

const char *leva_variant_name(LevaVariant v)
{
    return v == LEVA_PAPER ? "paper" : "correct";
}

void leva_operating_point(const LevaLinear *lin, double x_op[4], double u_op[2])
{
    memset(x_op, 0, 4 * sizeof *x_op);
    memset(u_op, 0, 2 * sizeof *u_op);
    if (lin->variant == LEVA_CORRECT) {
        /* deviations from hover at the model's gravity */
        x_op[0] = lin->eq.i_a;
        x_op[1] = lin->eq.omega;
        x_op[2] = lin->y_op;
        u_op[0] = lin->eq.v;
        u_op[1] = lin->g;
    }
}

/* ---- small dense helpers (4 x 4, row-major) ------------------------------ */

static void matmul(const double X[N][N], const double Y[N][N], double Z[N][N])
{
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) {
            double s = 0.0;
            for (int k = 0; k < N; k++)
                s += X[i][k] * Y[k][j];
            Z[i][j] = s;
        }
}

/* ---- transfer function ---------------------------------------------------- */

void leva_transfer(const LevaLinear *lin, int input, LevaTransfer *tf)
{
    assert(input == 0 || input == 1);
    double b[N];
    for (int i = 0; i < N; i++)
        b[i] = lin->B[i][input];
    const double d = lin->D[input];

    /* Faddeev-LeVerrier: N_0 = I; c_k = -tr(A N_{k-1}) / k; N_k = A N_{k-1} + c_k I.
     * det(sI - A) = s^4 + c_1 s^3 + ... + c_4,  adj(sI - A) = sum_k N_k s^(3-k).
     * The recursion cancels large terms (c_1 A against A^2 ...), so each result is
     * compared with a rounding bound carried alongside: M_k = |A| M_{k-1} + |c_k| I,
     * the same recursion in absolute values.  Below the bound the coefficient is
     * zero to rounding and set to exactly 0 (e.g. the poles at the origin: y is
     * an integrator, the y column of A is 0). */
    double Nk[N][N] = {{0}}, AN[N][N], Mk[N][N] = {{0}}, AM[N][N], absA[N][N];
    for (int i = 0; i < N; i++) {
        Nk[i][i] = 1.0;
        Mk[i][i] = 1.0;
        for (int j = 0; j < N; j++)
            absA[i][j] = fabs(lin->A[i][j]);
    }
    double c[N + 1], cn[N];     /* den coefficients; C N_k b */
    c[0] = 1.0;
    for (int k = 0; k < N; k++) {
        /* numerator term C N_k b and its bound |C| M_k |b| */
        double s = 0.0, sb = 0.0;
        for (int i = 0; i < N; i++)
            for (int j = 0; j < N; j++) {
                s += lin->C[i] * Nk[i][j] * b[j];
                sb += fabs(lin->C[i]) * Mk[i][j] * fabs(b[j]);
            }
        cn[k] = fabs(s) <= ROUND_TOL * sb ? 0.0 : s;

        matmul(lin->A, (const double (*)[N])Nk, AN);
        matmul((const double (*)[N])absA, (const double (*)[N])Mk, AM);
        double tr = 0.0, trb = 0.0;
        for (int i = 0; i < N; i++) {
            tr += AN[i][i];
            trb += AM[i][i];
        }
        double ck = -tr / (k + 1);
        if (fabs(ck) <= ROUND_TOL * trb)
            ck = 0.0;
        c[k + 1] = ck;
        for (int i = 0; i < N; i++)
            for (int j = 0; j < N; j++) {
                Nk[i][j] = AN[i][j] + (i == j ? ck : 0.0);
                Mk[i][j] = AM[i][j] + (i == j ? fabs(ck) : 0.0);
            }
    }

    /* num(s) = C adj(sI - A) b + d det(sI - A), degree <= 4, descending */
    double num[N + 1];
    num[0] = d;
    for (int k = 0; k < N; k++)
        num[k + 1] = cn[k] + d * c[k + 1];
    int lead = 0;
    while (lead < N && num[lead] == 0.0)
        lead++;
    memset(tf, 0, sizeof *tf);
    tf->den_deg = N;
    for (int k = 0; k <= N; k++)
        tf->den[k] = c[k];
    tf->num_deg = N - lead;
    for (int k = 0; k <= tf->num_deg; k++)
        tf->num[k] = num[lead + k];
    if (lin->order == N - 1) {
        /* the first state is decoupled (motor.model lag: a zero row and column,
         * no input, not in C): den = s den_3 and num = s num_3 exactly; the
         * constant terms are zero (to rounding) and the common s is dropped */
        tf->den_deg = N - 1;
        if (tf->num_deg > 0)
            tf->num_deg--;
        else
            tf->num[0] = 0.0;
    }
}

/* ---- roots ---------------------------------------------------------------- */

static int cmp_root(const void *a, const void *b)
{
    const LevaComplex *x = a, *y = b;
    if (x->re != y->re)
        return x->re < y->re ? 1 : -1;
    return (x->im < y->im) - (x->im > y->im);
}

/* Roots of p[0] s^deg + ... + p[deg] (descending, p[0] != 0). */
static int poly_roots(const double *p, int deg, LevaComplex *out)
{
    int nz = 0;
    while (deg > 0 && p[deg] == 0.0) {     /* exact roots at the origin */
        out[nz].re = out[nz].im = 0.0;
        nz++;
        deg--;
    }
    if (deg == 0)
        return nz;
    double a[N + 1], z[2 * N];
    for (int k = 0; k <= deg; k++)
        a[k] = p[deg - k];                  /* GSL wants ascending powers */
    gsl_poly_complex_workspace *w = gsl_poly_complex_workspace_alloc((size_t)deg + 1);
    if (!w)
        return -1;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int st = gsl_poly_complex_solve(a, (size_t)deg + 1, w, z);
    gsl_set_error_handler(old);
    gsl_poly_complex_workspace_free(w);
    if (st != GSL_SUCCESS)
        return -1;
    for (int k = 0; k < deg; k++) {
        double re = z[2 * k], im = z[2 * k + 1];
        if (fabs(im) <= 1e-12 * fabs(re))
            im = 0.0;
        out[nz].re = re;
        out[nz].im = im;
        nz++;
    }
    qsort(out, (size_t)nz, sizeof *out, cmp_root);
    return nz;
}

int leva_poles(const LevaTransfer *tf, LevaComplex out[4])
{
    return poly_roots(tf->den, tf->den_deg, out);
}

int leva_zeros(const LevaTransfer *tf, LevaComplex out[4])
{
    if (tf->num_deg <= 0)
        return 0;
    return poly_roots(tf->num, tf->num_deg, out);
}

static void poly_eval_jw(const double *p, int deg, double w, double *re, double *im)
{
    /* Horner in complex arithmetic: acc = acc * (j w) + p[k] */
    double ar = 0.0, ai = 0.0;
    for (int k = 0; k <= deg; k++) {
        double nr = -ai * w + p[k];
        double ni = ar * w;
        ar = nr;
        ai = ni;
    }
    *re = ar;
    *im = ai;
}

LevaComplex leva_freqresp(const LevaTransfer *tf, double w)
{
    double nr, ni, dr, di;
    poly_eval_jw(tf->num, tf->num_deg, w, &nr, &ni);
    poly_eval_jw(tf->den, tf->den_deg, w, &dr, &di);
    double dd = dr * dr + di * di;
    LevaComplex g = {(nr * dr + ni * di) / dd, (ni * dr - nr * di) / dd};
    return g;
}

/* ---- ranks ---------------------------------------------------------------- */

/* Scale v so that its largest |entry| is 1 (no-op for a zero vector). */
static void scale_to_unit_max(gsl_vector *v)
{
    double s = fmax(fabs(gsl_vector_max(v)), fabs(gsl_vector_min(v)));
    if (s > 0.0)
        gsl_vector_scale(v, 1.0 / s);
}

int leva_rank(const double *M, int rows, int cols)
{
    /* SVD needs rows >= cols: work on the transpose if not. */
    const bool tr = rows < cols;
    const int m = tr ? cols : rows, n = tr ? rows : cols;
    gsl_matrix *X = gsl_matrix_alloc((size_t)m, (size_t)n);
    gsl_matrix *V = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_vector *S = gsl_vector_alloc((size_t)n), *work = gsl_vector_alloc((size_t)n);
    assert(X && V && S && work);
    for (int i = 0; i < m; i++)
        for (int j = 0; j < n; j++)
            gsl_matrix_set(X, (size_t)i, (size_t)j, tr ? M[j * cols + i] : M[i * cols + j]);
    /* Equilibrate (rank is invariant under row and column scaling): the
     * Krylov columns A^k b differ by powers of |A| ~ 6e3. */
    for (int it = 0; it < 8; it++) {
        for (int i = 0; i < m; i++) {
            gsl_vector_view r = gsl_matrix_row(X, (size_t)i);
            scale_to_unit_max(&r.vector);
        }
        for (int j = 0; j < n; j++) {
            gsl_vector_view c = gsl_matrix_column(X, (size_t)j);
            scale_to_unit_max(&c.vector);
        }
    }
    /* GSL's status, with its handler off: a matrix with entries that are not
     * finite (a model at 1e308) has no rank, -1 */
    lev_gsl_quiet();
    int r = gsl_linalg_SV_decomp(X, V, S, work) == GSL_SUCCESS ? 0 : -1;
    const double smax = gsl_vector_get(S, 0);
    for (int j = 0; r >= 0 && j < n; j++)
        if (smax > 0.0 && gsl_vector_get(S, (size_t)j) > RANK_TOL * smax)
            r++;
    gsl_matrix_free(X);
    gsl_matrix_free(V);
    gsl_vector_free(S);
    gsl_vector_free(work);
    return r;
}

void leva_ranks(const LevaLinear *lin, LevaRanks *out)
{
    /* Krylov blocks K_k = A^k B, (4 x 2) each. */
    double K[N][N][2];
    for (int i = 0; i < N; i++)
        for (int u = 0; u < 2; u++)
            K[0][i][u] = lin->B[i][u];
    for (int k = 1; k < N; k++)
        for (int i = 0; i < N; i++)
            for (int u = 0; u < 2; u++) {
                double s = 0.0;
                for (int j = 0; j < N; j++)
                    s += lin->A[i][j] * K[k - 1][j][u];
                K[k][i][u] = s;
            }
    double ctrl_v[N * N], ctrl_vg[N * 2 * N];
    for (int i = 0; i < N; i++)
        for (int k = 0; k < N; k++) {
            ctrl_v[i * N + k] = K[k][i][0];
            for (int u = 0; u < 2; u++)
                ctrl_vg[i * 2 * N + 2 * k + u] = K[k][i][u];
        }
    out->controllability = leva_rank(ctrl_v, N, N);
    out->controllability_vg = leva_rank(ctrl_vg, N, 2 * N);

    /* observability rows C A^k */
    double obs[N * N], row[N];
    memcpy(row, lin->C, sizeof row);
    for (int k = 0; k < N; k++) {
        memcpy(&obs[k * N], row, sizeof row);
        double nr[N];
        for (int j = 0; j < N; j++) {
            double s = 0.0;
            for (int i = 0; i < N; i++)
                s += row[i] * lin->A[i][j];
            nr[j] = s;
        }
        memcpy(row, nr, sizeof row);
    }
    out->observability = leva_rank(obs, N, N);

    /* output controllability [CB CAB CA^2B CA^3B D] */
    double oc[2 * N + 2], ocv[N + 1];
    for (int k = 0; k < N; k++)
        for (int u = 0; u < 2; u++) {
            double s = 0.0;
            for (int i = 0; i < N; i++)
                s += lin->C[i] * K[k][i][u];
            oc[2 * k + u] = s;
            if (u == 0)
                ocv[k] = s;
        }
    oc[2 * N] = lin->D[0];
    oc[2 * N + 1] = lin->D[1];
    ocv[N] = lin->D[0];
    out->output_controllability = leva_rank(oc, 1, 2 * N + 2);
    out->output_controllability_v = leva_rank(ocv, 1, N + 1);
}

/* ---- frequency response ---------------------------------------------------- */

double leva_phase_deg(const LevaTransfer *tf, double w)
{
    /* arg G(jw) = arg(k) + sum arg(jw - z) - sum arg(jw - p): continuous in w
     * for roots off the imaginary axis, and -180 deg for a double integrator. */
    LevaComplex p[4], z[4];
    int np = leva_poles(tf, p), nz = leva_zeros(tf, z);
    double k = tf->num[0] / tf->den[0];
    double ph = k < 0.0 ? -M_PI : 0.0;
    for (int i = 0; i < nz; i++)
        ph += atan2(w - z[i].im, -z[i].re);
    for (int i = 0; i < np; i++)
        ph -= atan2(w - p[i].im, -p[i].re);
    return ph * 180.0 / M_PI;
}

void leva_freq_range(const LevaTransfer *tf, double *w_min, double *w_max)
{
    LevaComplex r[8];
    int n = leva_poles(tf, r);
    if (n < 0)
        n = 0;
    int m = leva_zeros(tf, r + n);
    if (m > 0)
        n += m;
    double lo = INFINITY, hi = 0.0;
    for (int i = 0; i < n; i++) {
        double a = hypot(r[i].re, r[i].im);
        if (a > 0.0) {
            lo = fmin(lo, a);
            hi = fmax(hi, a);
        }
    }
    if (hi == 0.0) {
        lo = 1.0;
        hi = 1.0;
    }
    *w_min = pow(10.0, floor(log10(lo)) - 2.0);
    *w_max = pow(10.0, ceil(log10(hi)) + 2.0);
}

void leva_bode(const LevaTransfer *tf, double w_min, double w_max, int n,
               double *w, double *mag_db, double *phase_deg)
{
    for (int i = 0; i < n; i++) {
        double u = n > 1 ? (double)i / (n - 1) : 0.0;
        w[i] = w_min * pow(w_max / w_min, u);
        LevaComplex g = leva_freqresp(tf, w[i]);
        mag_db[i] = 20.0 * log10(hypot(g.re, g.im));
        phase_deg[i] = leva_phase_deg(tf, w[i]);
    }
}

/* functions of u = ln w for the root finder */
typedef struct MarginCtx {
    const LevaTransfer *tf;
} MarginCtx;

static double f_gain(double u, void *ctx)
{
    LevaComplex g = leva_freqresp(((MarginCtx *)ctx)->tf, exp(u));
    return log(hypot(g.re, g.im));          /* 0 where |G| = 1 */
}

static double f_phase(double u, void *ctx)
{
    LevaComplex g = leva_freqresp(((MarginCtx *)ctx)->tf, exp(u));
    return g.im / hypot(g.re, g.im);        /* sin(arg G): 0 at -180 (and 0) deg */
}

static double refine(double (*f)(double, void *), MarginCtx *ctx, double lo, double hi)
{
    gsl_function F = {f, ctx};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    assert(s);
    lev_gsl_quiet();
    /* the bracket from the caller's sign change; a status other than success
     * (not finite values at the ends) keeps the midpoint */
    int st = gsl_root_fsolver_set(s, &F, lo, hi);
    double r = 0.5 * (lo + hi);
    for (int it = 0; st == GSL_SUCCESS && it < 200; it++) {
        if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS)
            break;
        r = gsl_root_fsolver_root(s);
        lo = gsl_root_fsolver_x_lower(s);
        hi = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(lo, hi, 0.0, 1e-14) == GSL_SUCCESS)
            break;
    }
    gsl_root_fsolver_free(s);
    return r;
}

int leva_margins(const LevaTransfer *tf, LevaMargins *out)
{
    out->gain = out->gain_crossover = out->phase_deg = out->phase_crossover = NAN;
    double w_lo, w_hi;
    leva_freq_range(tf, &w_lo, &w_hi);
    w_lo *= 1e-2;
    w_hi *= 1e2;
    MarginCtx ctx = {tf};
    const int n = 4000;
    const double u0 = log(w_lo), u1 = log(w_hi);
    double best_pm = NAN, best_gm = NAN;
    double pu = u0, pg = f_gain(u0, &ctx), pp = f_phase(u0, &ctx);
    for (int i = 1; i <= n; i++) {
        double u = u0 + (u1 - u0) * i / n;
        double g = f_gain(u, &ctx), ph = f_phase(u, &ctx);
        if ((pg < 0.0) != (g < 0.0) && isfinite(pg) && isfinite(g)) {
            double r = g == 0.0 ? u : refine(f_gain, &ctx, pu, u);
            double wc = exp(r);
            LevaComplex G = leva_freqresp(tf, wc);
            double pm = 180.0 + atan2(G.im, G.re) * 180.0 / M_PI;   /* (0, 360] */
            if (pm > 180.0)
                pm -= 360.0;
            if (isnan(best_pm) || fabs(pm) < fabs(best_pm)) {
                best_pm = pm;
                out->phase_deg = pm;
                out->gain_crossover = wc;
            }
        }
        if ((pp < 0.0) != (ph < 0.0)) {
            double r = ph == 0.0 ? u : refine(f_phase, &ctx, pu, u);
            double wp = exp(r);
            LevaComplex G = leva_freqresp(tf, wp);
            if (G.re < 0.0) {                                      /* -180, not 0 deg */
                double gm = 1.0 / hypot(G.re, G.im);
                if (isnan(best_gm) || fabs(log(gm)) < fabs(log(best_gm))) {
                    best_gm = gm;
                    out->gain = gm;
                    out->phase_crossover = wp;
                }
            }
        }
        pu = u;
        pg = g;
        pp = ph;
    }
    return 0;
}

int leva_rlocus(const LevaTransfer *tf, const double *K, int nK, LevaComplex *poles)
{
    const int n = tf->den_deg;
    for (int i = 0; i < nK; i++) {
        double p[N + 1];
        for (int k = 0; k <= n; k++)
            p[k] = tf->den[k];
        for (int k = 0; k <= tf->num_deg; k++)
            p[n - tf->num_deg + k] += K[i] * tf->num[k];
        if (p[0] == 0.0)
            return -1;
        if (poly_roots(p, n, poles + (size_t)i * n) != n)
            return -1;
    }
    return 0;
}

/* ---- stability -------------------------------------------------------------- */

LevaStability leva_stability(const LevaComplex *p, int n)
{
    double scale = 0.0;
    for (int i = 0; i < n; i++)
        scale = fmax(scale, hypot(p[i].re, p[i].im));
    const double tol = 1e-9 * (scale > 0.0 ? scale : 1.0);
    LevaStability s = LEVA_STABLE;
    for (int i = 0; i < n; i++) {
        if (p[i].re > tol)
            return LEVA_UNSTABLE;
        if (fabs(p[i].re) <= tol) {
            for (int j = 0; j < n; j++)
                if (j != i && fabs(p[j].re) <= tol && fabs(p[j].im - p[i].im) <= tol)
                    return LEVA_UNSTABLE;   /* repeated on the axis: grows like t^k */
            s = LEVA_MARGINAL;
        }
    }
    return s;
}

const char *leva_stability_name(LevaStability s)
{
    switch (s) {
    case LEVA_STABLE:   return "stable";
    case LEVA_MARGINAL: return "marginally stable";
    default:            return "unstable";
    }
}

void leva_verdict(const LevaTransfer *tf, char *buf, size_t size)
{
    LevaComplex p[4];
    int np = leva_poles(tf, p);
    LevaStability s = leva_stability(p, np < 0 ? 0 : np);
    int n0 = 0;
    for (int i = 0; i < np; i++)
        n0 += p[i].re == 0.0 && p[i].im == 0.0;
    /* proportional feedback: scan K over 12 decades */
    enum { NK = 241 };
    double K[NK];
    LevaComplex cl[NK * 4];
    for (int i = 0; i < NK; i++)
        K[i] = pow(10.0, -6.0 + 12.0 * i / (NK - 1));
    double k_lo = NAN, k_hi = NAN;
    bool unstable_below = false;    /* an unstable K below the first stable one */
    if (leva_rlocus(tf, K, NK, cl) == 0)
        for (int i = 0; i < NK; i++) {
            LevaStability cs = leva_stability(cl + (size_t)tf->den_deg * i, tf->den_deg);   /* leva_rlocus: den_deg roots per gain */
            if (cs == LEVA_STABLE) {
                if (isnan(k_lo))
                    k_lo = K[i];
                k_hi = K[i];
            } else if (cs == LEVA_UNSTABLE && isnan(k_lo))
                unstable_below = true;
        }
    int w = snprintf(buf, size, "open loop %s (%d pole%s at s = 0%s)", leva_stability_name(s),
                     n0, n0 == 1 ? "" : "s",
                     n0 >= 2 ? ": y is a double integrator of the speed" :
                     n0 == 1 ? ": y integrates vy" : "");
    if (w < 0 || (size_t)w >= size)
        return;
    if (isnan(k_lo))
        snprintf(buf + w, size - (size_t)w,
                 "; no proportional gain K in [1e-6, 1e6] stabilises the loop 1 + K G");
    else if (!unstable_below)
        snprintf(buf + w, size - (size_t)w,
                 "; proportional feedback 1 + K G is stable for 0 < K < about %.3g", k_hi);
    else
        snprintf(buf + w, size - (size_t)w,
                 "; proportional feedback 1 + K G is stable for K in about [%.3g, %.3g]",
                 k_lo, k_hi);
}

/* ---- zero-order hold -------------------------------------------------------- */

int leva_zoh(const LevaLinear *lin, double dt, double Phi[4][4], double Gam[4][2])
{
    return lev_zoh(N, 2, &lin->A[0][0], &lin->B[0][0], dt, &Phi[0][0], &Gam[0][0]);
}

int leva_linsim_init(LevaLinSim *s, const LevParams *p, LevaVariant variant, double dt,
                      const double x_abs[4], bool clamp)
{
    memset(s, 0, sizeof *s);
    leva_linearize_at(p, variant, x_abs[2], &s->lin);
    s->dt = dt;
    int rc = leva_zoh(&s->lin, dt, s->Phi, s->Gam);
    leva_operating_point(&s->lin, s->x_op, s->u_op);
    for (int i = 0; i < N; i++)
        s->x[i] = x_abs[i] - s->x_op[i];
    s->clamp = clamp;
    s->y_min = 0.0;
    s->y_max = p->tube_length - 2.0 * p->radius;
    return rc;
}

void leva_linsim_step(LevaLinSim *s, double v, double g)
{
    const double du[2] = {v - s->u_op[0], g - s->u_op[1]};
    double xn[N];
    for (int i = 0; i < N; i++) {
        double a = s->Gam[i][0] * du[0] + s->Gam[i][1] * du[1];
        for (int j = 0; j < N; j++)
            a += s->Phi[i][j] * s->x[j];
        xn[i] = a;
    }
    memcpy(s->x, xn, sizeof xn);
    if (s->clamp) {
        double y = s->x_op[2] + s->x[2];
        if (y < s->y_min) {
            s->x[2] = s->y_min - s->x_op[2];
            if (s->x_op[3] + s->x[3] < 0.0)
                s->x[3] = -s->x_op[3];
        } else if (y > s->y_max) {
            s->x[2] = s->y_max - s->x_op[2];
            if (s->x_op[3] + s->x[3] > 0.0)
                s->x[3] = -s->x_op[3];
        }
    }
    s->t += s->dt;
}

void leva_linsim_state(const LevaLinSim *s, double x_abs[4])
{
    for (int i = 0; i < N; i++)
        x_abs[i] = s->x_op[i] + s->x[i];
}
