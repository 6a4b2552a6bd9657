/* The floor of start-up cost: a program that links only the libraries the
 * simulation itself needs (ODE, GSL, libyaml), touches each once and exits.
 * bench_startup runs it beside `levitator --version` and a CSV-only run; the
 * ratio says what the program costs over the dynamic linker and these three.
 * Built without the rest of the project (see the Makefile's bench_startup_min). */
#include <gsl/gsl_math.h>
#include <gsl/gsl_poly.h>
#include <ode/ode.h>
#include <stdio.h>
#include <yaml.h>

int main(void)
{
    dInitODE2(0);
    dWorldID w = dWorldCreate();
    dWorldSetGravity(w, 0, -9.81, 0);
    double z[2];
    int n = gsl_poly_solve_quadratic(1.0, -3.0, 2.0, &z[0], &z[1]);   /* roots 1, 2 */
    yaml_parser_t p;
    int ok = yaml_parser_initialize(&p);
    yaml_parser_delete(&p);
    dWorldDestroy(w);
    dCloseODE();
    printf("min %d %g %g %d %s\n", n, z[0], z[1], ok, yaml_get_version_string());
    return 0;
}
