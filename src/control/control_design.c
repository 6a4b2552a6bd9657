/* The state-feedback design (see include/levitator/control.h for the design
 * model): ZOH of the reduced model, discrete LQR by Riccati iteration,
 * observer poles by placement (delay-aware) or a steady-state Kalman filter. */
#include "control/control_internal.h"
#include "core/core_gsl.h"
#include "core/core_zoh.h"
#include "levitator/analysis.h"

#include <assert.h>
#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#define RICCATI_MAX_ITER 200000
#define RICCATI_TOL      1e-13   /* relative change of P per iteration */

/* Kalman design noise (tachometer observer): process noise as a voltage
 * error on the input and an acceleration on the sphere (turbulence). */
#define KALMAN_SIGMA_V 0.1       /* V */
#define KALMAN_SIGMA_A 1.0       /* m/s^2 */
#define KALMAN_MIN_SIGMA_Y 1e-4  /* m, floor of the height noise used in the design */
#define KALMAN_MIN_SIGMA_W 0.1   /* rad/s */

/* ---- small dense linear algebra on row-major arrays (n <= 4) ---------------- */

/* C = A B, all n x n (C may not alias). */
static void mat_mul(int n, const double *A, const double *B, double *C)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int k = 0; k < n; k++)
                s += A[i * n + k] * B[k * n + j];
            C[i * n + j] = s;
        }
}

/* Eigenvalues of the n x n row-major matrix A (n <= 4).  0, or -1 when A is
 * not finite or GSL's QR iteration does not converge (weights near 1e308):
 * GSL's status, with its handler off (core/core_gsl.h). */
static int eigenvalues(int n, const double *A, double *re, double *im)
{
    double a[16];
    memcpy(a, A, sizeof(double) * (size_t)(n * n));
    for (int i = 0; i < n * n; i++)
        if (!isfinite(a[i]))
            return -1;
    gsl_matrix_view av = gsl_matrix_view_array(a, (size_t)n, (size_t)n);
    gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)n);
    gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc((size_t)n);
    int rc = ev && w ? gsl_eigen_nonsymm(&av.matrix, ev, w) : -1;
    for (int i = 0; rc == 0 && i < n; i++) {
        gsl_complex z = gsl_vector_complex_get(ev, (size_t)i);
        re[i] = GSL_REAL(z);
        im[i] = GSL_IMAG(z);
        if (!isfinite(re[i]) || !isfinite(im[i]))
            rc = -1;
    }
    if (w)
        gsl_eigen_nonsymm_free(w);
    if (ev)
        gsl_vector_complex_free(ev);
    return rc == 0 ? 0 : -1;
}

/* ---- design ---------------------------------------------------------------- */

/* ZOH discretization of (Ac, Bc), 3 states, over T: exp([[Ac, Bc], [0, 0]] T). */
static int zoh3(double Ac[LEVC_NX][LEVC_NX], const double Bc[LEVC_NX], double T,
                double Ad[LEVC_NX][LEVC_NX], double Bd[LEVC_NX])
{
    return lev_zoh(LEVC_NX, 1, &Ac[0][0], Bc, T, &Ad[0][0], Bd);
}

/* Discrete LQR with cross term, one input, n states:
 *   P = A'PA - (A'PB + N)(R + B'PB)^-1 (B'PA + N') + Q
 * solved by iterating the Riccati recursion on the equivalent problem without
 * cross term (A1 = A - B N'/R, Q1 = Q - N N'/R), from P = Q1.
 * Returns the iteration count, or -1 if it does not converge. */
static int dlqr(int n, const double *A, const double *B, const double *Q, double R,
                const double *N, double *P, double *K)
{
    double A1[16], Q1[16], Pn[16];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            A1[i * n + j] = A[i * n + j] - B[i] * N[j] / R;
            Q1[i * n + j] = Q[i * n + j] - N[i] * N[j] / R;
        }
    memcpy(P, Q1, sizeof(double) * (size_t)(n * n));
    for (int it = 1; it <= RICCATI_MAX_ITER; it++) {
        double PA[16], APA[16], PB[4], BPA[4], BPB = 0.0;
        mat_mul(n, P, A1, PA);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                double s = 0.0;
                for (int k = 0; k < n; k++)
                    s += A1[k * n + i] * PA[k * n + j];
                APA[i * n + j] = s;
            }
        for (int i = 0; i < n; i++) {
            double s = 0.0;
            for (int k = 0; k < n; k++)
                s += P[i * n + k] * B[k];
            PB[i] = s;
        }
        for (int i = 0; i < n; i++) {
            BPB += B[i] * PB[i];
            double s = 0.0;
            for (int k = 0; k < n; k++)
                s += B[k] * PA[k * n + i];
            BPA[i] = s;               /* (B' P A1)_i */
        }
        double den = R + BPB;
        double dmax = 0.0, pmax = 0.0;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                double v = Q1[i * n + j] + APA[i * n + j] - BPA[i] * BPA[j] / den;
                Pn[i * n + j] = v;
                dmax = fmax(dmax, fabs(v - P[i * n + j]));
                pmax = fmax(pmax, fabs(v));
            }
        memcpy(P, Pn, sizeof(double) * (size_t)(n * n));
        if (!isfinite(pmax))
            return -1;
        if (dmax <= RICCATI_TOL * pmax) {
            /* K = (R + B'PB)^-1 (B'PA1) + N'/R, with the final P */
            double PA2[16];
            mat_mul(n, P, A1, PA2);
            double bpb = 0.0;
            for (int i = 0; i < n; i++)
                for (int k = 0; k < n; k++)
                    bpb += B[i] * P[i * n + k] * B[k];
            for (int j = 0; j < n; j++) {
                double s = 0.0;
                for (int k = 0; k < n; k++)
                    s += B[k] * PA2[k * n + j];
                K[j] = s / (R + bpb) + N[j] / R;
            }
            return it;
        }
    }
    return -1;
}

/* Pick the observer's 3 poles from the n controller poles: the 3 slowest
 * (largest modulus), keeping conjugate pairs whole (when 3 would split a
 * pair, that pair gives one real pole at its modulus), each raised to the
 * power s: real p -> |p|^s, complex p -> |p|^s e^(i s arg p). */
static void observer_poles(int n, const double *re, const double *im, double s,
                           double *ore, double *oim)
{
    int idx[LEVC_NA];
    for (int i = 0; i < n; i++)
        idx[i] = i;
    for (int i = 0; i < n; i++)          /* sort by modulus, descending */
        for (int j = i + 1; j < n; j++)
            if (hypot(re[idx[j]], im[idx[j]]) > hypot(re[idx[i]], im[idx[i]])) {
                int t = idx[i]; idx[i] = idx[j]; idx[j] = t;
            }
    int k = 0;
    for (int i = 0; i < n && k < LEVC_NX; i++) {
        double r = re[idx[i]], q = im[idx[i]];
        double mod = hypot(r, q);
        if (fabs(q) < 1e-12 * fmax(1.0, mod)) {
            ore[k] = pow(mod, s); oim[k] = 0.0; k++;
        } else if (q > 0) {
            if (k + 2 <= LEVC_NX) {
                double a = atan2(q, r) * s, mm = pow(mod, s);
                ore[k] = mm * cos(a); oim[k] = mm * sin(a); k++;
                ore[k] = mm * cos(a); oim[k] = -mm * sin(a); k++;
            } else {
                ore[k] = pow(mod, s); oim[k] = 0.0; k++;
            }
        }
        /* q < 0: the partner of a pair already taken */
    }
    while (k < LEVC_NX) {                /* fewer than 3 design poles: should not happen */
        ore[k] = 0.0; oim[k] = 0.0; k++;
    }
}

/* Ackermann for the current estimator: eig((I - L C) Ad) = the poles.
 * L = phi(Ad) O^-1 e_3 with O = [C Ad; C Ad^2; C Ad^3]. */
static int place_observer(double Ad[LEVC_NX][LEVC_NX], const double C[LEVC_NX],
                          const double *pre, const double *pim, double L[LEVC_NX])
{
    /* characteristic polynomial z^3 + c2 z^2 + c1 z + c0 from the roots */
    double complex poly[4] = {1.0, 0.0, 0.0, 0.0};     /* poly[k]: coefficient of z^k, built up */
    int deg = 0;
    for (int r = 0; r < LEVC_NX; r++) {
        double complex p = pre[r] + pim[r] * I;
        for (int k = deg + 1; k >= 1; k--)
            poly[k] = poly[k - 1] - p * poly[k];
        poly[0] = -p * poly[0];
        deg++;
    }
    double c[3] = {creal(poly[0]), creal(poly[1]), creal(poly[2])};

    double A1[9], A2[9], A3[9];
    memcpy(A1, Ad, sizeof A1);
    mat_mul(3, A1, A1, A2);
    mat_mul(3, A2, A1, A3);
    double O[9];
    const double *pw[3] = {A1, A2, A3};
    for (int r = 0; r < 3; r++)
        for (int j = 0; j < 3; j++) {
            double s = 0.0;
            for (int k = 0; k < 3; k++)
                s += C[k] * pw[r][k * 3 + j];
            O[r * 3 + j] = s;
        }
    gsl_matrix_view ov = gsl_matrix_view_array(O, 3, 3);
    gsl_permutation *perm = gsl_permutation_alloc(3);
    int sg;
    double e3[3] = {0.0, 0.0, 1.0}, q[3];
    gsl_vector_view bv = gsl_vector_view_array(e3, 3), qv = gsl_vector_view_array(q, 3);
    int rc = gsl_linalg_LU_decomp(&ov.matrix, perm, &sg);
    double det = gsl_linalg_LU_det(&ov.matrix, sg);
    if (rc == 0 && det != 0.0 && isfinite(det))
        rc = gsl_linalg_LU_solve(&ov.matrix, perm, &bv.vector, &qv.vector);
    else
        rc = -1;
    gsl_permutation_free(perm);
    if (rc != 0)
        return -1;
    for (int i = 0; i < 3; i++) {
        double s = 0.0;
        for (int j = 0; j < 3; j++) {
            double phi = A3[i * 3 + j] + c[2] * A2[i * 3 + j] + c[1] * A1[i * 3 + j] +
                         (i == j ? c[0] : 0.0);
            s += phi * q[j];
        }
        L[i] = s;
    }
    return 0;
}

/* Ackermann, prediction form, one output, n states (n <= LEVC_NX +
 * LEVC_MAX_DELAY): eig(A - L C) = the n poles.
 *   L = phi(A) O^-1 e_n,  O = [C; C A; ...; C A^(n-1)],  phi the pole polynomial.
 * A is row-major n x n.  0, or -1 when (A, C) is not observable. */
static int place_prediction(int n, const double *A, const double *C, const double *pre,
                            const double *pim, double *L)
{
    double complex poly[LEVC_NX + LEVC_MAX_DELAY + 1] = {1.0};
    for (int r = 0; r < n; r++) {
        double complex p = pre[r] + pim[r] * I;
        for (int k = r + 1; k >= 1; k--)
            poly[k] = poly[k - 1] - p * poly[k];
        poly[0] = -p * poly[0];
    }
    gsl_matrix *O = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_matrix *Pw = gsl_matrix_alloc((size_t)n, (size_t)n);    /* A^k */
    gsl_matrix *Ph = gsl_matrix_calloc((size_t)n, (size_t)n);   /* phi(A) */
    gsl_matrix *T = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_permutation *perm = gsl_permutation_alloc((size_t)n);
    gsl_vector *en = gsl_vector_calloc((size_t)n), *q = gsl_vector_alloc((size_t)n);
    gsl_matrix_const_view Av = gsl_matrix_const_view_array(A, (size_t)n, (size_t)n);
    gsl_matrix_set_identity(Pw);
    int rc = 0;
    for (int k = 0; k <= n; k++) {
        /* row k of O: C A^k (k < n); phi += c_k A^k */
        if (k < n)
            for (int j = 0; j < n; j++) {
                double s = 0.0;
                for (int i = 0; i < n; i++)
                    s += C[i] * gsl_matrix_get(Pw, (size_t)i, (size_t)j);
                gsl_matrix_set(O, (size_t)k, (size_t)j, s);
            }
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                gsl_matrix_set(Ph, (size_t)i, (size_t)j, gsl_matrix_get(Ph, (size_t)i, (size_t)j) +
                               creal(poly[k]) * gsl_matrix_get(Pw, (size_t)i, (size_t)j));
        if (gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1.0, Pw, &Av.matrix, 0.0, T) != 0)
            rc = -1;
        gsl_matrix_memcpy(Pw, T);
    }
    gsl_vector_set(en, (size_t)(n - 1), 1.0);
    int sg;
    if (gsl_linalg_LU_decomp(O, perm, &sg) != 0 || gsl_linalg_LU_det(O, sg) == 0.0 ||
        !isfinite(gsl_linalg_LU_det(O, sg)) || gsl_linalg_LU_solve(O, perm, en, q) != 0)
        rc = -1;
    for (int i = 0; rc == 0 && i < n; i++) {
        double s = 0.0;
        for (int j = 0; j < n; j++)
            s += gsl_matrix_get(Ph, (size_t)i, (size_t)j) * gsl_vector_get(q, (size_t)j);
        L[i] = s;
        if (!isfinite(s))
            rc = -1;
    }
    gsl_matrix_free(O); gsl_matrix_free(Pw); gsl_matrix_free(Ph); gsl_matrix_free(T);
    gsl_permutation_free(perm);
    gsl_vector_free(en); gsl_vector_free(q);
    return rc;
}

/* The delay-augmented observer gain (see LevcDesign.nd): the current-form
 * gain La (3 + nd entries) for the measurement s_nd. */
static int place_delayed(double Ad[LEVC_NX][LEVC_NX], const double *pre, const double *pim,
                         int nd, double *La)
{
    /* reduced state z = [x; s_1 .. s_nd-1] (n = 2 + nd), the pair (Az, Cz) with
     * Cz = Ca Aa restricted: it reads s_nd-1 (or y when nd = 1) */
    enum { NM = LEVC_NX + LEVC_MAX_DELAY };
    int n = LEVC_NX + nd - 1;
    double Az[NM * NM] = {0}, Cz[NM] = {0}, zr[NM] = {0}, zi[NM] = {0}, Lz[NM];
    for (int i = 0; i < LEVC_NX; i++)
        for (int j = 0; j < LEVC_NX; j++)
            Az[i * n + j] = Ad[i][j];
    if (nd >= 2) {
        Az[LEVC_NX * n + 1] = 1.0;                       /* s_1+ = y */
        for (int j = 2; j <= nd - 1; j++)                /* s_j+ = s_j-1 */
            Az[(LEVC_NX + j - 1) * n + (LEVC_NX + j - 2)] = 1.0;
        Cz[LEVC_NX + nd - 2] = 1.0;
    } else {
        Cz[1] = 1.0;
    }
    for (int i = 0; i < LEVC_NX; i++) {
        zr[i] = pre[i];
        zi[i] = pim[i];
    }
    if (place_prediction(n, Az, Cz, zr, zi, Lz) != 0)
        return -1;
    for (int i = 0; i < n; i++)
        La[i] = Lz[i];
    La[n] = 1.0;                                         /* s_nd: take the reading */
    return 0;
}

/* Steady-state Kalman gain (current-estimator form) for ny outputs:
 *   P = A P A' - A P C' (C P C' + V)^-1 C P A' + W  (a priori covariance)
 *   L = P C' (C P C' + V)^-1.  0 or -1. */
static int kalman_gain(double Ad[LEVC_NX][LEVC_NX], int ny, double C[2][LEVC_NX],
                       double W[LEVC_NX][LEVC_NX], const double V[2], double L[LEVC_NX][2])
{
    double P[3][3];
    memcpy(P, W, sizeof P);
    for (int it = 0; it < RICCATI_MAX_ITER; it++) {
        /* S = C P C' + V (ny x ny), G = P C' S^-1 (3 x ny) */
        double PC[3][2] = {{0}}, S[2][2] = {{0}}, Si[2][2], G[3][2] = {{0}};
        for (int i = 0; i < 3; i++)
            for (int o = 0; o < ny; o++)
                for (int k = 0; k < 3; k++)
                    PC[i][o] += P[i][k] * C[o][k];
        for (int o = 0; o < ny; o++)
            for (int p = 0; p < ny; p++) {
                for (int k = 0; k < 3; k++)
                    S[o][p] += C[o][k] * PC[k][p];
                if (o == p)
                    S[o][p] += V[o];
            }
        if (ny == 1) {
            Si[0][0] = 1.0 / S[0][0];
        } else {
            double det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
            Si[0][0] = S[1][1] / det; Si[1][1] = S[0][0] / det;
            Si[0][1] = -S[0][1] / det; Si[1][0] = -S[1][0] / det;
        }
        for (int i = 0; i < 3; i++)
            for (int o = 0; o < ny; o++)
                for (int p = 0; p < ny; p++)
                    G[i][o] += PC[i][p] * Si[p][o];
        /* a posteriori M = P - G C P ; P+ = A M A' + W */
        double M[3][3], AM[3][3], Pn[3][3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double s = P[i][j];
                for (int o = 0; o < ny; o++)
                    s -= G[i][o] * PC[j][o];
                M[i][j] = s;
            }
        mat_mul(3, &Ad[0][0], &M[0][0], &AM[0][0]);
        double dmax = 0.0, pmax = 0.0;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double s = W[i][j];
                for (int k = 0; k < 3; k++)
                    s += AM[i][k] * Ad[j][k];
                Pn[i][j] = s;
                dmax = fmax(dmax, fabs(s - P[i][j]));
                pmax = fmax(pmax, fabs(s));
            }
        memcpy(P, Pn, sizeof P);
        if (!isfinite(pmax))
            return -1;
        if (dmax <= RICCATI_TOL * pmax) {
            memcpy(L, G, sizeof G);
            return 0;
        }
    }
    return -1;
}

int levc_sample_period(const LevModel *m, double *T, char *err, size_t err_size)
{
    if (!(m->input.sample_period > 0.0)) {
        levc_set_err(err, err_size, "%s: input.sample_period: must be > 0", m->source);
        return -1;
    }
    /* the controller samples on physics steps: a whole number of steps */
    *T = fmax(1.0, round(m->input.sample_period / m->dt)) * m->dt;
    return 0;
}

/* input.q: 4 weights [i_a, omega, y, vy] or 5 with the integral of the
 * height error, each finite and >= 0; input.r > 0.  0, or -1 with the
 * message in err. */
static int check_weights(const LevModel *m, char *err, size_t err_size)
{
    const LevInputSpec *in = &m->input;
    int nq = in->n_q;
    if (nq != 4 && nq != 5) {
        levc_set_err(err, err_size, "%s: input.q: state_feedback needs 4 weights [i_a, omega, y, vy] "
                "or 5 with the integral of the height error, got %d", m->source, nq);
        return -1;
    }
    for (int i = 0; i < nq; i++)
        if (!(in->q[i] >= 0.0) || !isfinite(in->q[i])) {
            levc_set_err(err, err_size, "%s: input.q: weight %d must be finite and >= 0", m->source, i + 1);
            return -1;
        }
    if (!(in->r > 0.0) || !isfinite(in->r)) {
        levc_set_err(err, err_size, "%s: input.r: must be > 0", m->source);
        return -1;
    }
    return 0;
}

/* The LQR gain K of the n-state discrete model d->Ad, d->Bd with the cost
 * d->Q, d->R, d->N (the DARE solved by dlqr: P, K, the iteration count), and
 * the closed-loop poles eig(Ad - Bd K) inside the unit circle.  0, or -1 with
 * the message in err. */
static int lqr_gain(const LevModel *m, LevcDesign *d, char *err, size_t err_size)
{
    int n = d->n;
    double A[16], B[4], Q[16], N[4], P[16], K[4];
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            A[i * n + j] = d->Ad[i][j];
            Q[i * n + j] = d->Q[i][j];
        }
        B[i] = d->Bd[i];
        N[i] = d->N[i];
    }
    int it = dlqr(n, A, B, Q, d->R, N, P, K);
    if (it < 0) {
        levc_set_err(err, err_size, "%s: input.q: the Riccati iteration did not converge "
                "(weights must make height and its integral observable in the cost: "
                "q for y > 0)", m->source);
        return -1;
    }
    d->riccati_iterations = it;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++)
            d->P[i][j] = P[i * n + j];
        d->K[i] = K[i];
    }
    double Acl[16];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            Acl[i * n + j] = A[i * n + j] - B[i] * K[j];
    if (eigenvalues(n, Acl, d->ctrl_re, d->ctrl_im) != 0) {
        levc_set_err(err, err_size, "%s: input.q: cannot design with these values (the "
                     "closed-loop eigenvalues do not converge)", m->source);
        return -1;
    }
    for (int i = 0; i < n; i++)
        if (hypot(d->ctrl_re[i], d->ctrl_im[i]) >= 1.0) {
            levc_set_err(err, err_size, "%s: input.q: the LQR loop is not stable (a weight on y "
                    "is needed)", m->source);
            return -1;
        }
    return 0;
}

/* The set-point weight (d->sp_weight, d->z_jump) from the gains and the
 * closed-loop poles of the n-state design. */
static void setpoint_weight(LevcDesign *d)
{
    int n = d->n;
    /* set-point weight: the reference zero 1 - K_z T / (b K_y) on the slowest
     * closed-loop pole when it is real (see control.h) */
    d->sp_weight = 1.0;
    d->z_jump = 0.0;
    if (d->integrator && d->K[1] > 0.0 && d->K[3] > 0.0) {
        int is = 0;
        for (int i = 1; i < n; i++)
            if (hypot(d->ctrl_re[i], d->ctrl_im[i]) > hypot(d->ctrl_re[is], d->ctrl_im[is]))
                is = i;
        double ps = d->ctrl_re[is];
        if (fabs(d->ctrl_im[is]) <= 1e-12 && ps > 0.0 && ps < 1.0) {
            d->sp_weight = levc_clamp(d->K[3] * d->T / (d->K[1] * (1.0 - ps)), 0.0, 1.0);
            d->z_jump = (1.0 - d->sp_weight) * d->K[1] / d->K[3];
        }
    }
}

/* The observer on the 3-state model Ad3, Bd3: with the height alone, poles
 * observer_speed times faster than the loop's, augmented with the sensor
 * delay's chain; with a tachometer too, the steady-state Kalman gain.  0, or
 * -1 with the message in err. */
static int design_observer(const LevModel *m, LevcDesign *d, double Ad3[LEVC_NX][LEVC_NX],
                           const double Bd3[LEVC_NX], char *err, size_t err_size)
{
    const LevInputSpec *in = &m->input;
    int n = d->n;
    /* observer */
    d->ny = m->sensor.tachometer ? 2 : 1;
    d->Cm[0][1] = 1.0;
    d->Cm[1][0] = 1.0;
    if (d->ny == 1) {
        if (!(in->observer_speed >= 1.0)) {
            levc_set_err(err, err_size, "%s: input.observer_speed: must be >= 1", m->source);
            return -1;
        }
        observer_poles(n, d->ctrl_re, d->ctrl_im, in->observer_speed, d->obs_re, d->obs_im);
        double Lc[LEVC_NX];
        if (place_observer(Ad3, d->Cm[0], d->obs_re, d->obs_im, Lc) != 0) {
            levc_set_err(err, err_size, "%s: sensor: height alone does not observe the state", m->source);
            return -1;
        }
        for (int i = 0; i < LEVC_NX; i++)
            d->L[i][0] = d->La[i] = Lc[i];
        /* sensor delay in whole sample periods: augment with the chain */
        double nd = round(m->sensor.delay / d->T);
        if (nd > LEVC_MAX_DELAY) {
            levc_set_err(err, err_size, "%s: sensor.delay: the observer models at most %d sample "
                    "periods (%g s), got %g s", m->source, LEVC_MAX_DELAY,
                    LEVC_MAX_DELAY * d->T, m->sensor.delay);
            return -1;
        }
        d->nd = (int)nd;
        if (d->nd > 0 && place_delayed(Ad3, d->obs_re, d->obs_im, d->nd, d->La) != 0) {
            levc_set_err(err, err_size, "%s: sensor.delay: the delayed height does not observe the "
                    "state", m->source);
            return -1;
        }
    } else {
        d->kalman = true;
        double W[LEVC_NX][LEVC_NX] = {{0}};
        for (int i = 0; i < LEVC_NX; i++)
            for (int j = 0; j < LEVC_NX; j++)
                W[i][j] = KALMAN_SIGMA_V * KALMAN_SIGMA_V * Bd3[i] * Bd3[j];
        W[2][2] += (KALMAN_SIGMA_A * d->T) * (KALMAN_SIGMA_A * d->T);
        double sy = fmax(m->sensor.noise_std, m->sensor.quantization / sqrt(12.0));
        double V[2] = {pow(fmax(sy, KALMAN_MIN_SIGMA_Y), 2),
                       pow(fmax(m->sensor.tach_noise_std, KALMAN_MIN_SIGMA_W), 2)};
        if (kalman_gain(Ad3, 2, d->Cm, W, V, d->L) != 0) {
            levc_set_err(err, err_size, "%s: sensor: the Kalman filter design did not converge", m->source);
            return -1;
        }
        for (int i = 0; i < LEVC_NX; i++) {
            d->obs_re[i] = NAN;
            d->obs_im[i] = NAN;
        }
    }
    return 0;
}

int levc_design(const LevModel *m, LevcDesign *d, char *err, size_t err_size)
{
    /* the design model: the nominal scene (with its design: section), not a
     * sweep's perturbed plant (model.h, lev_design_params) */
    const LevParams *p = lev_design_params(m);
    const LevInputSpec *in = &m->input;
    memset(d, 0, sizeof *d);
    lev_gsl_quiet();   /* every GSL status below is checked (core/core_gsl.h) */

    if (levc_sample_period(m, &d->T, err, err_size) != 0)
        return -1;

    /* The reduced design model below takes the DC motor's current as
     * quasi-static (a first-order motor); a PT2 motor has a second-order
     * speed response that this model does not hold. */
    if (p->motor_model != LEV_MOTOR_DC) {
        levc_set_err(err, err_size, "%s: input.type: state_feedback is designed on the DC motor "
                "(motor.model dc); motor.model %s is not supported: use input.type pid",
                m->source, lev_motor_model_name(p->motor_model));
        return -1;
    }
    LevaLinear lin;
    leva_linearize(p, LEVA_CORRECT, &lin);
    d->v_hover = lin.eq.v;
    d->omega_hover = lin.eq.omega;
    d->i_hover = lin.eq.i_a;
    /* quasi-static current i = (v - k w)/R in J w' = k i - b w */
    d->a_m = p->b / p->J + p->k * p->k / (p->J * p->R);
    d->b_m = p->k / (p->J * p->R);
    d->c_t = lin.A[3][1];
    d->Ac[0][0] = -d->a_m;
    d->Ac[1][2] = 1.0;
    d->Ac[2][0] = d->c_t;
    d->Ac[2][2] = lin.A[3][3];   /* dvy'/dvy: 0 for the paper's law, the gap law's damping */
    d->Bc[0] = d->b_m;

    double Ad3[LEVC_NX][LEVC_NX], Bd3[LEVC_NX];
    if (zoh3(d->Ac, d->Bc, d->T, Ad3, Bd3) != 0) {
        levc_set_err(err, err_size, "%s: input.sample_period: cannot discretize the model", m->source);
        return -1;
    }

    /* weights */
    if (check_weights(m, err, err_size) != 0)
        return -1;
    int nq = in->n_q;
    d->integrator = nq == 5;
    d->n = d->integrator ? 4 : 3;
    for (int i = 0; i < LEVC_NX; i++) {
        for (int j = 0; j < LEVC_NX; j++)
            d->Ad[i][j] = Ad3[i][j];
        d->Bd[i] = Bd3[i];
    }
    if (d->integrator) {
        d->Ad[3][1] = d->T;      /* z+ = z + T (y - y_ref) */
        d->Ad[3][3] = 1.0;
    }
    /* per-sample cost on [w, y, vy, z] and the current via i = (u - k w)/R */
    double q0 = in->q[0], R2 = p->R * p->R;
    d->Q[0][0] = in->q[1] + q0 * p->k * p->k / R2;
    d->Q[1][1] = in->q[2];
    d->Q[2][2] = in->q[3];
    if (d->integrator)
        d->Q[3][3] = in->q[4];
    d->R = in->r + q0 / R2;
    d->N[0] = -q0 * p->k / R2;

    if (lqr_gain(m, d, err, err_size) != 0)
        return -1;

    setpoint_weight(d);

    return design_observer(m, d, Ad3, Bd3, err, err_size);
}
