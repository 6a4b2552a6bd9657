/* Zero-order hold through the matrix exponential (see core_zoh.h). */
#include "core/core_zoh.h"

#include <assert.h>
#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

int lev_zoh(int n, int m, const double *A, const double *B, double h, double *Phi, double *Gam)
{
    assert(n > 0 && m >= 0 && n + m <= LEV_ZOH_MAX);
    const int s = n + m;
    double mm[LEV_ZOH_MAX * LEV_ZOH_MAX] = {0}, ee[LEV_ZOH_MAX * LEV_ZOH_MAX];
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++)
            mm[i * s + j] = A[i * n + j] * h;
        for (int u = 0; u < m; u++)
            mm[i * s + n + u] = B[i * m + u] * h;
    }
    gsl_matrix_view M = gsl_matrix_view_array(mm, (size_t)s, (size_t)s);
    gsl_matrix_view E = gsl_matrix_view_array(ee, (size_t)s, (size_t)s);
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int rc = gsl_linalg_exponential_ss(&M.matrix, &E.matrix, GSL_PREC_DOUBLE);
    gsl_set_error_handler(old);
    if (rc != GSL_SUCCESS)
        return -1;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            Phi[i * n + j] = ee[i * s + j];
            if (!isfinite(Phi[i * n + j]))
                return -1;
        }
        for (int u = 0; u < m; u++) {
            Gam[i * m + u] = ee[i * s + n + u];
            if (!isfinite(Gam[i * m + u]))
                return -1;
        }
    }
    return 0;
}
