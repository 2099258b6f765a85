/*
 * Dormand-Prince 5(4) with a PI step-size controller (Hairer, Norsett and
 * Wanner, Solving ODEs I, II.4 and II.5), written for co-simulation: it lands
 * exactly on the end of each integration call and keeps the step size it wanted
 * for the next one. No allocation: the work arrays live in OdeSolver or on the stack.
 */
#ifndef ODE_DOPRI5_H
#define ODE_DOPRI5_H

#include "glider_physics.h"

/* The dimension is fixed at compile time so that the stage loops unroll. */
#define ODE_DIM GLIDER_N_STATES

typedef void (*OdeRhs)(void *context, double t, const double *y, double *dydt);

typedef struct {
    int dim;            /* ODE_DIM, kept so that a restored state can be checked */
    double rtol, atol;  /* error scale atol + rtol * |y| per component */
    double h;           /* step the controller wants next; 0 lets ode_integrate choose */
    double err_old;     /* previous accepted error norm, for the PI controller */
    double err_old_beta;/* err_old^beta, kept so that a step takes one pow() */
    long steps, rejected, rhs_evals;
    double fsal[ODE_DIM];  /* f(t_end, y) of the last call's last step */
    double fsal_t;
    int fsal_valid;
} OdeSolver;

typedef enum {
    ODE_OK = 0,
    ODE_STEP_TOO_SMALL,   /* the error test kept failing down to roundoff: diverging or stiff */
    ODE_NOT_FINITE,       /* the right-hand side produced NaN or infinity */
    ODE_TOO_MANY_STEPS
} OdeStatus;

void ode_init(OdeSolver *s, double rtol, double atol);

/* Advance y from *t to t_end (> *t). On failure *t and y hold the last accepted point.
 * rhs_unchanged: f is the function of the previous call (no input changed in between),
 * so the last stage of that call is this call's first. */
OdeStatus ode_integrate(OdeSolver *s, OdeRhs f, void *context, double *t, double *y,
                        double t_end, long max_steps, int rhs_unchanged);

const char *ode_status_message(OdeStatus status);

#endif
