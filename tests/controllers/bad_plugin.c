/* Plugins that fail in one way each, for tests/cli/test_controllers.sh:
 * compiled with -DNULL_CREATE (create refuses, quoting its params), -DNAN_STEP (NaN from
 * t = 0.5 s), -DNO_SYMBOL (no lev_controller_plugin), -DBAD_ABI (ABI 99),
 * or nothing (a constant 3.2 V). */
#include "levitator/controller.h"
#include <math.h>
#include <stdio.h>
static int dummy;
static void *cr(double T, const char *p, char *err, size_t n) {
    (void)T;
#ifdef NULL_CREATE
    snprintf(err, n, "refused params '%s'", p); return NULL;
#else
    (void)p; (void)err; (void)n; return &dummy;
#endif
}
static double st(void *s, const LevCtrlSample *x) { (void)s;
#ifdef NAN_STEP
    if (x->t >= 0.5) return NAN;
#endif
    return 3.2 + 0*x->t; }
static void de(void *s) { (void)s; }
#ifndef NO_SYMBOL
const LevCtrlPlugin *lev_controller_plugin(void) {
#ifdef BAD_ABI
    static const LevCtrlPlugin p = {99, cr, st, de};
#else
    static const LevCtrlPlugin p = {LEV_CONTROLLER_ABI, cr, st, de};
#endif
    return &p; }
#else
int other_symbol(void);
int other_symbol(void) { return 0; }
#endif
