/* The inside of the tube as an ODE geom: an infinite smooth cylinder wall of
 * radius R around the world y axis, colliding with spheres that live inside it. */
#ifndef LEV_SIM_TUBE_H
#define LEV_SIM_TUBE_H

#include <ode/ode.h>

/* Create the wall geom (not in any space). Registers the geom class on first
 * use (after dInitODE2). Destroy it with dGeomDestroy. */
dGeomID lev_tube_wall_create(double inner_radius);

#endif
