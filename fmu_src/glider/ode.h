/*
 * The FMU's integrator, written for co-simulation: it returns the state at the end
 * of each integration call (landing on it, or interpolating a step that went past
 * it) and keeps the step size it wanted for the next one; it lands on the kinks of
 * the right-hand side (see OdeSwitching). No allocation: the work arrays live in
 * OdeSolver or on the stack.
 *
 * Two methods share one error norm, and the integrator switches between them the
 * way LSODA switches between Adams and BDF:
 * - Dormand-Prince 5(4) with a PI controller (Hairer, Norsett and Wanner, Solving
 *   ODEs I, II.4-II.5) for transients. It watches its own stability (the h*lambda
 *   estimate of Hairer's DOPRI5); when the step has been held by stability, not
 *   accuracy, for STIFF_VOTES steps in a row (on a steady glide the heave and pitch
 *   modes, about -7/s, cap it near 0.45 s) it hands over to
 * - ROS34PW2, the Rosenbrock-W method of Rang and Angermann (BIT 45, 2005): order 3
 *   with an embedded order 2, L-stable, stiffly accurate; as a W-method it keeps
 *   its order with an old Jacobian, so one finite-difference Jacobian serves many
 *   steps. When its step falls below the step at which Dormand-Prince went stiff, and
 *   is not growing, accuracy rules again and Dormand-Prince takes over.
 * Neither method cuts its steps to land on a communication point: the state there comes
 * from the step's continuous extension (Dormand-Prince's own of order 4; the cubic
 * Hermite interpolant, order 3, for the Rosenbrock method), so that a hold is crossed in
 * steps of minutes.
 * Out of the subspace (the glider out of its vertical plane) two things change: the
 * quadrature unknowns (those no other rate depends on: the track x, y, z and the heading,
 * which only the track's rates depend on) leave the Rosenbrock method's error norm and are
 * integrated over each of its steps by Lobatto's 5-point rule on the step's interpolant of
 * the others, held to the absolute tolerance (a turning track is a circle, which an order 3
 * method follows only in short steps); and Dormand-Prince flies a few steps below its
 * stability limit before it hands over, so that a lightly damped mode it kept alive there
 * decays as it does in the water.
 */
#ifndef ODE_H
#define ODE_H

#include "glider_physics.h"

/* The dimension is fixed at compile time so that the stage loops unroll. */
#define ODE_DIM GLIDER_N_STATES
/* The error norm is sqrt(sum over all ODE_DIM components of (error / scale)^2 / ODE_NORM_DIM): the RMS
 * over the 2-D model's states, to which the third dimension's add nothing in the vertical plane, so
 * that a flight in the plane takes the 2-D model's steps, bit for bit. */
#ifndef ODE_NORM_DIM
#define ODE_NORM_DIM GLIDER_PLANE_STATES
#endif
/* Whether the Jacobian's column j is a central difference (else forward): the model's choice. */
#ifndef ODE_CENTRAL_DIFFERENCE
#define ODE_CENTRAL_DIFFERENCE GLIDER_CENTRAL_DIFFERENCE
#endif
#ifndef ODE_N_SWITCHES /* tests/c/ode_kinks.c sets its own */
#define ODE_N_SWITCHES GLIDER_N_SWITCHES
#endif
/* The subspace a call may be confined to (see ode_integrate's `reduced`): its first ODE_SUB_DIM
 * unknowns and first ODE_SUB_SWITCHES switching functions, the glider's vertical plane. */
#ifndef ODE_SUB_DIM
#define ODE_SUB_DIM GLIDER_PLANE_STATES
#endif
#ifndef ODE_SUB_SWITCHES
#define ODE_SUB_SWITCHES GLIDER_PLANE_SWITCHES
#endif
typedef char ode_subspace_is_part_of_the_space[(ODE_SUB_DIM <= ODE_DIM && ODE_SUB_SWITCHES <= ODE_N_SWITCHES) ? 1 : -1];

/* The right-hand side on one branch: side[i] (+1 or -1) says on which side of switching function
 * i's zero to evaluate f, continued smoothly past the zero, so that f is smooth within a step. */
typedef void (*OdeRhs)(void *context, const signed char *side, double t, const double *y, double *dydt);

/* Switching functions: ODE_N_SWITCHES smooth functions of (t, y) whose zeros are the kinks of the
 * right-hand side (where a clamp starts or stops limiting); the first n of them into g. Each step holds every function's side;
 * when one changes sign within the step, the integrator finds the zero on the step's cubic Hermite
 * interpolant, throws the step away, lands on the zero and changes that side there. No step
 * straddles a kink, so the methods keep their order and their error estimates stay honest. */
typedef void (*OdeSwitching)(void *context, double t, const double *y, int n, double *g);

typedef enum { ODE_DOPRI5 = 0, ODE_ROS34PW2 = 1 } OdeMethod;

typedef struct {
    int dim;            /* ODE_DIM, kept so that a restored state can be checked */
    double rtol, atol;  /* error scale atol + rtol * |y| per component */
    double h;           /* step the controller wants next; 0 lets ode_integrate choose */
    OdeMethod method;   /* the method in use */
    int stiff_votes;    /* Dormand-Prince steps held by stability, since the last run of plain ones */
    int nonstiff_votes; /* consecutive Dormand-Prince steps not held by stability */
    int accuracy_votes; /* consecutive Rosenbrock steps below h_stiff */
    double h_stiff;     /* the Dormand-Prince step when it went stiff */
    double h_ros_max;   /* the longest step of the Rosenbrock stretch under way */
    int futile;         /* Rosenbrock stretches in a row that stepped no further than Dormand-Prince */
    int damping;        /* out of the plane: Dormand-Prince steps left, below its stability limit, before a hand-over */
    double h_damp;      /* their step */
    double err_old;     /* previous accepted error norm, for the PI controller */
    double err_old_beta;/* err_old^beta, kept so that a step takes one pow() */
    long steps, rejected, rhs_evals, stiff_steps;
    long kinks;         /* switching points located and landed on */
    signed char side[ODE_N_SWITCHES];  /* the branch f is held on (0: no switching functions) */
    /* No step is cut to land on t_end: the last step may end past t_end, and y(t_end) comes from
     * the step's continuous extension (Hairer's dense output of order 4 for Dormand-Prince, the cubic
     * Hermite for the Rosenbrock method). The next call resumes from the end of that step if f is
     * unchanged; otherwise it restarts at t_end, with a step of at most the communication step. */
    int ahead;                          /* the last step ended at t_ahead > the t_end returned */
    int ahead_n;                        /* the n of that step */
    double t_ahead, y_ahead[ODE_DIM];
    double dense_t0, dense_h, dense[5][ODE_DIM];  /* the continuous extension of that step */
    double fsal[ODE_DIM];  /* f(t_end, y) of the last call's last step */
    double fsal_t;
    int fsal_valid;
    double jacobian[ODE_DIM][ODE_DIM];  /* for the Rosenbrock method, reused */
    int jacobian_age;                   /* steps it has served; < 0: none */
    int jacobian_n;                     /* the n it was formed for (its first n rows and columns) */
    /* The LU factors of W = I - h gamma J, kept while h does not change. Columns of J that are zero
     * (f does not depend on x or on y, nor on z under water) keep W's columns unit vectors, so only
     * the other unknowns (w_active) are factored; the passive ones follow from their own rows. */
    double w_lu[ODE_DIM][ODE_DIM];
    double w_inv_diag[ODE_DIM];
    signed char w_pivot[ODE_DIM], w_active[ODE_DIM], w_passive[ODE_DIM];
    int w_n_active;
    /* The quadrature unknowns (out of the plane): those only other quadrature unknowns' rates depend on
     * (x, y and z under water; then the heading, on which only x' and y' depend in still or steady
     * water), from the Jacobian's pattern. quadrature[j]: 0 for the others, else 1 + the unknown's
     * level (0: its rate depends on no quadrature unknown; the heading's, z's), and the sweeps a
     * Rosenbrock step's quadrature needs (1 + the highest level; 0: none). */
    signed char quadrature[ODE_DIM];
    int quadrature_sweeps;
    int dense_quadrature;               /* the continuous extension's quadrature unknowns are q_dense's */
    double q_dense[5][ODE_DIM];         /* their theta^1 ... theta^5 coefficients */
    double w_h;                         /* the h of the factors; 0: none */
} OdeSolver;

typedef enum {
    ODE_OK = 0,
    ODE_STEP_TOO_SMALL,   /* the error test kept failing down to roundoff: diverging */
    ODE_NOT_FINITE,       /* the right-hand side produced NaN or infinity */
    ODE_TOO_MANY_STEPS
} OdeStatus;

void ode_init(OdeSolver *s, double rtol, double atol);

/* Advance y from *t to t_end (> *t). On failure *t and y hold the last accepted point.
 * g: the switching functions of f (NULL: f is smooth).
 * reduced: the caller vouches that y stays in the subspace of its first ODE_SUB_DIM unknowns for the
 * whole call: f's other components are exactly 0 wherever those of y are the call's (so that they
 * keep their values exactly), and the switching functions from ODE_SUB_SWITCHES on keep their signs.
 * The call then integrates, differentiates and factors the subspace alone (the glider's vertical
 * plane, where the third dimension's states and rates are exact zeros), and takes the steps, to the
 * bit, that the full call would have taken.
 * rhs_unchanged: f is the function of the previous call (no input changed in between), so the
 * last evaluation of that call is this call's first. Otherwise the call is a restart: an input's
 * value or slope jumped at *t (a corner), so f is evaluated afresh; the Jacobian is kept unless a
 * switching function changed sign there (a W-method keeps its order with an old Jacobian).
 * rhs_autonomous: f does not depend on t (the Rosenbrock method then needs no df/dt). */
OdeStatus ode_integrate(OdeSolver *s, OdeRhs f, OdeSwitching g, void *context, double *t, double *y,
                        double t_end, long max_steps, int rhs_unchanged, int rhs_autonomous, int reduced);

const char *ode_status_message(OdeStatus status);

/* NULL if s (restored from bytes a host handed back) is memory this solver can run on, else why not. */
const char *ode_invalid(const OdeSolver *s);

#endif
