/* CSV writer of a run (see run_csv.h). */
#include "run/run_csv.h"

#include "core/core_input.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int lev_csv_create(LevCsvWriter *w, const LevModel *m, const char *path, char *err, size_t n)
{
    memset(w, 0, sizeof *w);
    /* A period of at most one step writes every step (there is a grid time
     * within dt/2 of each sample); stepping `next` by a period far below dt
     * (1e-300) would never pass t, so it is not stepped at all.  Above dt,
     * each step of `next` advances it by more than dt, so the loop of
     * lev_csv_observe runs at most twice per sample. */
    w->period = m->csv_period > m->dt ? m->csv_period : 0.0;
    w->half_dt = 0.5 * m->dt;
    w->closed_loop = lev_input_is_closed_loop(&m->input);
    w->y_measured = !w->closed_loop && m->sensor.active;
    w->extra = m->csv_extra;
    if (lev_outfile_open(&w->out, path, err, n) != 0)
        return -1;
    fputs("t,v,i_a,omega,y,vy,v_cmd,x,z,grille,wall,cap", w->out.fp);
    if (w->closed_loop)
        fputs(",setpoint,y_meas,u,xhat_i_a,xhat_omega,xhat_y,xhat_vy", w->out.fp);
    if (w->y_measured)
        fputs(",y_measured", w->out.fp);
    if (w->extra)
        fputs(",vx,vz,radial,spin_x,spin_y,spin_z,f_grille,f_wall,f_cap", w->out.fp);
    fputc('\n', w->out.fp);
    return 0;
}

int lev_csv_observe(LevCsvWriter *w, const LevSample *s)
{
    if (w->period > 0.0) {
        if (s->t < w->next - w->half_dt)
            return 0;
        while (w->next <= s->t + w->half_dt)
            w->next += w->period;
    }
    char line[1024];   /* 28 fields of at most 24 characters */
    char *p = line;
    /* decimals: t to 0.1 us, V to uV, A to 0.1 uA, rad/s to 1e-4, m to nm */
    p += lev_fmt_fixed(p, s->t, 7);       *p++ = ',';
    p += lev_fmt_fixed(p, s->v, 6);       *p++ = ',';
    p += lev_fmt_fixed(p, s->i_a, 7);     *p++ = ',';
    p += lev_fmt_fixed(p, s->omega, 4);   *p++ = ',';
    p += lev_fmt_fixed(p, s->y, 9);       *p++ = ',';
    p += lev_fmt_fixed(p, s->vy, 9);      *p++ = ',';
    p += lev_fmt_fixed(p, s->v_cmd, 6);   *p++ = ',';
    p += lev_fmt_fixed(p, s->pos[0], 9);  *p++ = ',';
    p += lev_fmt_fixed(p, s->pos[2], 9);  *p++ = ',';
    *p++ = (s->contacts & LEV_CONTACT_GRILLE) ? '1' : '0'; *p++ = ',';
    *p++ = (s->contacts & LEV_CONTACT_WALL) ? '1' : '0';   *p++ = ',';
    *p++ = (s->contacts & LEV_CONTACT_CAP) ? '1' : '0';
    if (w->closed_loop) {
        *p++ = ','; p += lev_fmt_fixed(p, s->setpoint, 9);
        *p++ = ','; p += lev_fmt_fixed(p, s->y_meas, 9);
        *p++ = ','; p += lev_fmt_fixed(p, s->u, 6);
        *p++ = ','; p += lev_fmt_fixed(p, s->xhat[0], 7);
        *p++ = ','; p += lev_fmt_fixed(p, s->xhat[1], 4);
        *p++ = ','; p += lev_fmt_fixed(p, s->xhat[2], 9);
        *p++ = ','; p += lev_fmt_fixed(p, s->xhat[3], 9);
    }
    if (w->y_measured) {
        *p++ = ','; p += lev_fmt_fixed(p, s->y_meas, 9);
    }
    if (w->extra) {
        /* m/s and m to nm; rad/s to 1e-4; N to nN */
        *p++ = ','; p += lev_fmt_fixed(p, s->vel[0], 9);
        *p++ = ','; p += lev_fmt_fixed(p, s->vel[2], 9);
        *p++ = ','; p += lev_fmt_fixed(p, s->radial, 9);
        for (int k = 0; k < 3; k++) {
            *p++ = ','; p += lev_fmt_fixed(p, s->angvel[k], 4);
        }
        for (int k = 0; k < 3; k++) {
            *p++ = ','; p += lev_fmt_fixed(p, s->normal_force[k], 9);
        }
    }
    *p++ = '\n';
    w->rows++;
    return fwrite(line, 1, (size_t)(p - line), w->out.fp) == (size_t)(p - line) ? 0 : -1;
}

int lev_csv_finish(LevCsvWriter *w, char *err, size_t n)
{
    return lev_outfile_commit(&w->out, err, n);
}

void lev_csv_abort(LevCsvWriter *w)
{
    lev_outfile_abort(&w->out);
}
