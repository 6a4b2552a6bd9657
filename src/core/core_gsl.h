/* levitator — GSL's error handler off, for every caller of GSL.
 *
 * GSL's default handler calls abort() on any error (a matrix exponential that
 * overflows, an eigenvalue iteration that does not converge with weights near
 * 1e308): a process exit 134 instead of a message.  With the handler off,
 * every GSL call returns its status, and every caller checks it (a design
 * that fails is "cannot design with these values", exit 2).  The CLI turns
 * it off at start-up; the library's creation paths (lev_sim_create,
 * levc_design, the analysis entry points) call it again, so a program that
 * links the library without the CLI gets the same behaviour.  Idempotent. */
#ifndef LEV_CORE_GSL_H
#define LEV_CORE_GSL_H

void lev_gsl_quiet(void);

#endif
