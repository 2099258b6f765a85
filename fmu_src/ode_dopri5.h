/*
 * Dormand-Prince 5(4) with a PI step-size controller (Hairer, Norsett and
 * Wanner, Solving ODEs I, II.4 and II.5), written for co-simulation: it lands
 * exactly on the end of each integration call and keeps the step size it wanted
 * for the next one. No allocation: the work arrays live on the stack.
 */
#ifndef ODE_DOPRI5_H
#define ODE_DOPRI5_H

#define ODE_MAX_DIM 8

typedef void (*OdeRhs)(void *context, double t, const double *y, double *dydt);

typedef struct {
    int dim;
    double rtol, atol;  /* error scale atol + rtol * |y| per component */
    double h;           /* step the controller wants next; 0 lets ode_integrate choose */
    double err_old;     /* previous accepted error norm, for the PI controller */
    long steps, rejected, rhs_evals;
} OdeSolver;

typedef enum {
    ODE_OK = 0,
    ODE_STEP_TOO_SMALL,   /* the error test kept failing down to roundoff: diverging or stiff */
    ODE_NOT_FINITE,       /* the right-hand side produced NaN or infinity */
    ODE_TOO_MANY_STEPS
} OdeStatus;

void ode_init(OdeSolver *s, int dim, double rtol, double atol);

/* Advance y from *t to t_end (> *t). On failure *t and y hold the last accepted point. */
OdeStatus ode_integrate(OdeSolver *s, OdeRhs f, void *context, double *t, double *y,
                        double t_end, long max_steps);

const char *ode_status_message(OdeStatus status);

#endif
