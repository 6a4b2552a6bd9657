/* Analytic sphere-inside-cylinder collider, registered with dCreateGeomClass.
 *
 * A sphere of radius r centred at c touches the wall of a tube of inner radius R
 * (axis = world y) when rho = |(c_x, c_z)| > R - r. One contact:
 *   position  on the wall, at (R c_x / rho, c_y, R c_z / rho)
 *   normal    the outward radial direction (c_x, 0, c_z) / rho; ODE's convention for
 *             collide(o1 = tube, o2 = sphere): moving o2 by -normal * depth separates
 *   depth     rho + r - R                                                           */
#include "sim/sim_tube.h"

#include <math.h>

static int tube_class = -1;

typedef struct TubeData {
    double radius; /* m, inner */
} TubeData;

static int collide_tube_sphere(dGeomID tube, dGeomID sphere, int flags, dContactGeom *contact,
                               int skip)
{
    (void)skip;
    if ((flags & 0xffff) < 1)
        return 0;
    const TubeData *td = dGeomGetClassData(tube);
    const dReal *c = dGeomGetPosition(sphere);
    double r = dGeomSphereGetRadius(sphere);
    double rho = hypot(c[0], c[2]);
    double depth = rho + r - td->radius;
    if (depth <= 0.0)
        return 0;
    double nx = 1.0, nz = 0.0; /* a sphere exactly on the axis cannot touch unless r >= R */
    if (rho > 0.0) {
        nx = c[0] / rho;
        nz = c[2] / rho;
    }
    contact->pos[0] = td->radius * nx;
    contact->pos[1] = c[1];
    contact->pos[2] = td->radius * nz;
    contact->normal[0] = nx;
    contact->normal[1] = 0.0;
    contact->normal[2] = nz;
    contact->depth = depth;
    contact->g1 = tube;
    contact->g2 = sphere;
    contact->side1 = contact->side2 = -1;
    return 1;
}

static dColliderFn *get_collider(int num)
{
    return num == dSphereClass ? collide_tube_sphere : NULL;
}

static void infinite_aabb(dGeomID g, dReal aabb[6])
{
    (void)g;
    for (int k = 0; k < 6; k++)
        aabb[k] = (k % 2) ? dInfinity : -dInfinity;
}

void lev_tube_class_forget(void) { tube_class = -1; }

dGeomID lev_tube_wall_create(double inner_radius)
{
    if (tube_class < 0) {
        dGeomClass cls = {0};
        cls.bytes = (int)sizeof(TubeData);
        cls.collider = get_collider;
        cls.aabb = infinite_aabb;
        tube_class = dCreateGeomClass(&cls);
    }
    dGeomID g = dCreateGeom(tube_class);
    TubeData *td = dGeomGetClassData(g);
    td->radius = inner_radius;
    return g;
}
