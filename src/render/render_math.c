/* The renderer's 4x4 matrices, column-major double[16] (m[col * 4 + row]). */
#include "render/render_internal.h"

#include <math.h>
#include <string.h>


void levr_m4_identity(double *m)
{
    memset(m, 0, 16 * sizeof *m);
    m[0] = m[5] = m[10] = m[15] = 1;
}

void levr_m4_mul(double *out, const double *a, const double *b)
{
    double r[16];
    for (int c = 0; c < 4; c++)
        for (int i = 0; i < 4; i++) {
            double s = 0;
            for (int k = 0; k < 4; k++)
                s += a[k * 4 + i] * b[c * 4 + k];
            r[c * 4 + i] = s;
        }
    memcpy(out, r, sizeof r);
}

void levr_m4_translate(double *m, double x, double y, double z)
{
    levr_m4_identity(m);
    m[12] = x;
    m[13] = y;
    m[14] = z;
}

void levr_m4_scale(double *m, double x, double y, double z)
{
    levr_m4_identity(m);
    m[0] = x;
    m[5] = y;
    m[10] = z;
}

/* Rotation by angle a (rad) about axis 0 = x, 1 = y, 2 = z. */
void levr_m4_rot(double *m, int axis, double a)
{
    levr_m4_identity(m);
    double c = cos(a), s = sin(a);
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    m[i * 4 + i] = c;
    m[i * 4 + j] = s;
    m[j * 4 + i] = -s;
    m[j * 4 + j] = c;
}

/* Unit quaternion (w, x, y, z) -> rotation. */
void levr_m4_quat(double *m, const double *q)
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double n = sqrt(w * w + x * x + y * y + z * z);
    if (!(n > 0)) {
        levr_m4_identity(m);
        return;
    }
    w /= n; x /= n; y /= n; z /= n;
    levr_m4_identity(m);
    m[0] = 1 - 2 * (y * y + z * z);
    m[1] = 2 * (x * y + w * z);
    m[2] = 2 * (x * z - w * y);
    m[4] = 2 * (x * y - w * z);
    m[5] = 1 - 2 * (x * x + z * z);
    m[6] = 2 * (y * z + w * x);
    m[8] = 2 * (x * z + w * y);
    m[9] = 2 * (y * z - w * x);
    m[10] = 1 - 2 * (x * x + y * y);
}

void levr_m4_lookat(double *m, const double *eye, const double *target)
{
    double f[3] = {target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]};
    double fl = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (int k = 0; k < 3; k++)
        f[k] /= fl;
    double up[3] = {0, 1, 0};
    double s[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
    double sl = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int k = 0; k < 3; k++)
        s[k] /= sl;
    double u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]};
    levr_m4_identity(m);
    for (int k = 0; k < 3; k++) {
        m[k * 4 + 0] = s[k];
        m[k * 4 + 1] = u[k];
        m[k * 4 + 2] = -f[k];
    }
    m[12] = -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
    m[13] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
    m[14] = f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2];
}

void levr_m4_perspective(double *m, double fovy, double aspect, double znear, double zfar)
{
    double t = 1.0 / tan(fovy / 2);
    memset(m, 0, 16 * sizeof *m);
    m[0] = t / aspect;
    m[5] = t;
    m[10] = (zfar + znear) / (znear - zfar);
    m[11] = -1;
    m[14] = 2 * zfar * znear / (znear - zfar);
}

void levr_to_float(float *out, const double *in, int n)
{
    for (int k = 0; k < n; k++)
        out[k] = (float)in[k];
}
