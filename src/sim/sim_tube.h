/* The inside of the tube as an ODE geom: an infinite smooth cylinder wall of
 * radius R around the world y axis, colliding with spheres that live inside it. */
#ifndef LEV_SIM_TUBE_H
#define LEV_SIM_TUBE_H

#include <ode/ode.h>

/* Create the wall geom (not in any space). Registers the geom class on first
 * use (after dInitODE2). Destroy it with dGeomDestroy. */
dGeomID lev_tube_wall_create(double inner_radius);

/* Forget the registered class: after ODE was closed (dCloseODE clears the
 * user classes), the next lev_tube_wall_create registers it again.  ODE has
 * dMaxUserClasses (4) slots per initialisation; each copy of this code in a
 * process (the program's, an FMU's) takes one while ODE is up. */
void lev_tube_class_forget(void);

#endif
