/*
 * The integrator's quadrature unknowns on a problem with an exact solution: a vehicle at speed V on
 * a heading psi that turns at a commanded rate omega (held over each 1 s call, as an FMU holds its
 * input; +OMEGA1 until T1, then -OMEGA2): psi' = omega, x' = V cos(psi), y' = V sin(psi), so that
 * psi is a quadrature unknown of level 0 and x, y of level 1; beside them a stiff decay d' = -STIFF d
 * (which makes Dormand-Prince hand over to the Rosenbrock method) and slow decays y_k' = -y_k / 100.
 * The track is two circular arcs.
 *
 * usage: ode_quadrature TOLERANCE   prints: max position error (m), max heading error (rad),
 * integrator steps, of them Rosenbrock, evaluations
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "ode.h"

enum { X, Y, PSI, D };
static const double V = 0.5, OMEGA1 = 0.01, OMEGA2 = 0.012, T1 = 400.0, T_END = 1200.0, STIFF = 200.0, SLOW = 1e4;

static double omega(double t) { return t < T1 ? OMEGA1 : -OMEGA2; }

static double held_omega;

static void rhs(void *ctx, const signed char *side, double t, const double *y, double *dy) {
    (void)ctx, (void)side, (void)t;
    dy[X] = V * cos(y[PSI]);
    dy[Y] = V * sin(y[PSI]);
    dy[PSI] = held_omega;
    dy[D] = -STIFF * y[D];
    for (int k = D + 1; k < ODE_DIM; k++) dy[k] = -y[k] / SLOW;
}

static void exact(double t, double *x, double *y, double *psi) {
    if (t <= T1) {
        *psi = OMEGA1 * t;
        *x = V * sin(*psi) / OMEGA1;
        *y = V * (1.0 - cos(*psi)) / OMEGA1;
        return;
    }
    double x1, y1, psi1, w = -OMEGA2;
    exact(T1, &x1, &y1, &psi1);
    *psi = psi1 + w * (t - T1);
    *x = x1 + V * (sin(*psi) - sin(psi1)) / w;
    *y = y1 - V * (cos(*psi) - cos(psi1)) / w;
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: ode_quadrature TOLERANCE\n");
        return 2;
    }
    double tol = atof(argv[1]);
    OdeSolver s;
    ode_init(&s, tol, tol);
    double y[ODE_DIM] = {0}, t = 0.0, worst_position = 0.0, worst_heading = 0.0;
    y[D] = 1.0;
    for (int k = D + 1; k < ODE_DIM; k++) y[k] = 1.0;
    for (int call = 0; t < T_END; call++) {
        double previous = held_omega;
        held_omega = omega(t);
        int unchanged = call > 0 && held_omega == previous;
        if (ode_integrate(&s, rhs, NULL, NULL, &t, y, t + 1.0, 100000, unchanged, 1, 0) != ODE_OK) {
            fprintf(stderr, "ode_quadrature: the integration failed at t = %g\n", t);
            return 1;
        }
        double x, yy, psi;
        exact(t, &x, &yy, &psi);
        worst_position = fmax(worst_position, fmax(fabs(y[X] - x), fabs(y[Y] - yy)));
        worst_heading = fmax(worst_heading, fabs(y[PSI] - psi));
    }
    printf("%.3e %.3e %ld %ld %ld\n", worst_position, worst_heading, s.steps, s.stiff_steps, s.rhs_evals);
    return 0;
}
