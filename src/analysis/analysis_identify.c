/* Motor identification from steady-state measurements (paper Tables 3, 4). */
#include "levitator/analysis.h"
#include "core/core_gsl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_fit.h>

int leva_fit_line(const double *x, const double *y, int n, bool intercept, LevaFit *out)
{
    lev_gsl_quiet();   /* gsl_fit's status is checked below */
    memset(out, 0, sizeof *out);
    out->has_intercept = intercept;
    if (n < (intercept ? 3 : 2))
        return -1;
    double mean = 0.0, tss = 0.0;
    for (int k = 0; k < n; k++)
        mean += y[k];
    mean /= n;
    for (int k = 0; k < n; k++)
        tss += (y[k] - mean) * (y[k] - mean);
    int st;
    if (intercept) {
        double c0, c1, cov00, cov01, cov11, ss;
        st = gsl_fit_linear(x, 1, y, 1, (size_t)n, &c0, &c1, &cov00, &cov01, &cov11, &ss);
        out->intercept = c0;
        out->slope = c1;
        out->intercept_se = sqrt(cov00);
        out->slope_se = sqrt(cov11);
        out->rss = ss;
    } else {
        double c1, cov11, ss;
        st = gsl_fit_mul(x, 1, y, 1, (size_t)n, &c1, &cov11, &ss);
        out->slope = c1;
        out->slope_se = sqrt(cov11);
        out->rss = ss;
    }
    if (st != 0 || !isfinite(out->slope) || !isfinite(out->intercept))
        return -1;
    out->r2 = tss > 0.0 ? 1.0 - out->rss / tss : NAN;
    return 0;
}

int leva_identify_motor(const double *i, const double *w, const double *e, int n, double R,
                        double L, double t_m, bool use_intercept, LevaMotorId *out, char *err, size_t err_size)
{
    memset(out, 0, sizeof *out);
    out->n = n;
    out->R = R;
    out->L = L;
    out->t_m = t_m;
    if (n < 3) {
        snprintf(err, err_size, "identify: %d rows; the fits need at least 3", n);
        return -1;
    }
    if (leva_fit_line(w, e, n, false, &out->kv_origin) != 0 ||
        leva_fit_line(w, e, n, true, &out->kv_affine) != 0) {
        snprintf(err, err_size, "identify: back-EMF vs speed: degenerate data (equal speeds?)");
        return -1;
    }
    out->use_intercept = use_intercept;
    out->k = use_intercept ? out->kv_affine.slope : out->kv_origin.slope;
    /* paper eq. 22 at steady state: k_T i_a = b w, with k_T = k_v */
    double *tau = malloc(sizeof *tau * (size_t)n);
    if (!tau) {
        snprintf(err, err_size, "identify: out of memory");
        return -1;
    }
    for (int k = 0; k < n; k++)
        tau[k] = out->k * i[k];
    int bad = leva_fit_line(w, tau, n, false, &out->b_origin) != 0 ||
              leva_fit_line(w, tau, n, true, &out->b_affine) != 0;
    free(tau);
    if (bad) {
        snprintf(err, err_size, "identify: torque vs speed: degenerate data");
        return -1;
    }
    out->b = use_intercept ? out->b_affine.slope : out->b_origin.slope;
    out->J = t_m * (R * out->b + out->k * out->k) / R;     /* eq. 24 */
    out->inv_L = 1.0 / L;
    out->R_over_L = R / L;
    out->k_over_L = out->k / L;
    out->k_over_J = out->k / out->J;
    out->b_over_J = out->b / out->J;
    return 0;
}
