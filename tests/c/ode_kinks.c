/*
 * The integrator on a problem with two rate limits of the glider's kind and an exact solution:
 * two first-order lags m_k' = clamp((c_k(t) - m_k)/tau_k, -r_k, +r_k) behind ramps too steep for
 * them (so each saturates and unsaturates), four switching functions, and the other components
 * decaying, y' = -y. Built with -DODE_N_SWITCHES=4 -DODE_SUB_SWITCHES=2: adding a second limit is two
 * more switching functions and its branch in the right-hand side, nothing in ode.c.
 *
 * The calls are 1 s long and each holds the commands' value and slope from its start, as an FMU
 * holds its input over a communication step (the ramps' corners fall on call boundaries).
 *
 * usage: ode_kinks TOLERANCE [plain|subspace]   prints: max error, kinks located, evaluations
 * ("plain": the clamps evaluated as they are and no switching functions, steps straddle the kinks)
 *
 * "subspace": the second lag rests at its command and the components from ODE_SUB_DIM on are 0, the
 * others decay stiffly (y' = -STIFF y, so that the Rosenbrock method and its Jacobian fly too); the
 * flight is flown twice, by full calls and by calls confined to the subspace (ode_integrate's
 * `reduced`, with ODE_SUB_SWITCHES = 2: the resting lag's functions keep their signs), and prints
 * max error, 1 if both flights are the same to the bit at every call's end (0 if not), steps of each,
 * evaluations of each.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ode.h"

typedef struct {
    double c0, c1, t_a, t_b, tau, r;  /* command c0 until t_a, ramp to c1 at t_b, rate limit r */
} Channel;

static const Channel CH[2] = {{0.56, 2.2, 5.0, 35.0, 2.0, 0.05}, {3.0, 1.0, 12.0, 22.0, 1.5, 0.12}};

static double command(const Channel *c, double t) {
    if (t < c->t_a) return c->c0;
    if (t >= c->t_b) return c->c1;
    return c->c0 + (c->c1 - c->c0) * (t - c->t_a) / (c->t_b - c->t_a);
}

/* The exact m(t), m(0) = c0, for a ramp that saturates the limit before it ends. */
static double exact(const Channel *c, double t) {
    double a = (c->c1 - c->c0) / (c->t_b - c->t_a), s = a > 0 ? 1.0 : -1.0, A = fabs(a);
    if (t <= c->t_a) return c->c0;
    double t_s = c->t_a + c->tau * log(1.0 / (1.0 - c->r / A));  /* saturates */
    if (t <= t_s) return c->c0 + a * (t - c->t_a) - a * c->tau * (1.0 - exp(-(t - c->t_a) / c->tau));
    double m_s = c->c0 + a * (t_s - c->t_a) - a * c->tau * (1.0 - exp(-(t_s - c->t_a) / c->tau));
    double m_b = m_s + s * c->r * (c->t_b - t_s);
    double t_e = c->t_b + (fabs(c->c1 - m_b) - c->r * c->tau) / c->r;  /* unsaturates */
    if (t <= t_e) return m_s + s * c->r * (t - t_s);
    return c->c1 - s * c->r * c->tau * exp(-(t - t_e) / c->tau);
}

static int plain, subspace;
static const double STIFF = 200.0;

/* As an FMU's input: the value and slope set at the start of each call, extrapolated over it. */
static double held_value[2], held_rate[2], held_time;

static double held(int k, double t) { return held_value[k] + held_rate[k] * (t - held_time); }

static void hold(double t) {
    for (int k = 0; k < 2; k++) {
        int resting = subspace && k == 1;
        held_value[k] = resting ? CH[k].c0 : command(&CH[k], t);
        held_rate[k] = !resting && t >= CH[k].t_a && t < CH[k].t_b ? (CH[k].c1 - CH[k].c0) / (CH[k].t_b - CH[k].t_a) : 0.0;
    }
    held_time = t;
}

static double flow(int k, double t, double m, const signed char *side) {
    const Channel *c = &CH[k];
    double u = (held(k, t) - m) / c->tau;
    if (plain || !side[0]) return u > c->r ? c->r : u < -c->r ? -c->r : u;
    if (side[0] > 0) return c->r;
    if (side[1] < 0) return -c->r;
    return u;
}

static void rhs(void *ctx, const signed char *side, double t, const double *y, double *dy) {
    (void)ctx;
    for (int i = 0; i < ODE_DIM; i++) dy[i] = (subspace ? -STIFF : -1.0) * y[i];
    dy[0] = flow(0, t, y[0], side);
    dy[1] = flow(1, t, y[1], side + 2);
}

static void switching(void *ctx, double t, const double *y, int n, double *g) {
    (void)ctx, (void)n;
    for (int k = 0; k < 2; k++) {
        double u = (held(k, t) - y[k]) / CH[k].tau;
        g[2 * k] = u - CH[k].r;
        g[2 * k + 1] = u + CH[k].r;
    }
}

/* The 80 s flight in 1 s calls (the ramps' corners fall on them); its worst error against the exact
 * solution, its state at every call's end into track (80 x ODE_DIM), 0 if a call failed. */
static int fly(OdeSolver *s, double tol, int reduced, double *worst, double *track) {
    double y[ODE_DIM], t = 0.0;
    ode_init(s, tol, tol);
    for (int i = 0; i < ODE_DIM; i++) y[i] = subspace && i >= ODE_SUB_DIM ? 0.0 : 1.0;
    y[0] = CH[0].c0;
    y[1] = CH[1].c0;
    *worst = 0.0;
    for (int step = 0; step < 80; step++) {
        double t_end = step + 1.0;
        int corner = 0;
        for (int k = 0; k < 2; k++) corner |= t == CH[k].t_a || t == CH[k].t_b;
        hold(t);
        if (ode_integrate(s, rhs, plain ? NULL : switching, NULL, &t, y, t_end, 100000, !corner, 0, reduced) != ODE_OK)
            return 0;
        *worst = fmax(*worst, fabs(y[0] - exact(&CH[0], t)));
        *worst = fmax(*worst, fabs(y[1] - (subspace ? CH[1].c0 : exact(&CH[1], t))));
        for (int i = 2; i < ODE_DIM; i++)
            *worst = fmax(*worst, fabs(y[i] - (subspace ? (i >= ODE_SUB_DIM ? 0.0 : exp(-STIFF * t)) : exp(-t))));
        memcpy(track + step * ODE_DIM, y, sizeof y);
    }
    return 1;
}

int main(int argc, char **argv) {
    if (argc < 2) return 2;
    double tol = atof(argv[1]);
    plain = argc > 2 && !strcmp(argv[2], "plain");
    subspace = argc > 2 && !strcmp(argv[2], "subspace");
    static double full[80 * ODE_DIM], reduced[80 * ODE_DIM];
    OdeSolver s, r;
    double worst, worst_reduced;
    if (!fly(&s, tol, 0, &worst, full)) return 1;
    if (!subspace) {
        printf("%.3e %ld %ld\n", worst, s.kinks, s.rhs_evals);
        return 0;
    }
    if (!fly(&r, tol, 1, &worst_reduced, reduced)) return 1;
    printf("%.3e %d %ld %ld %ld %ld\n", fmax(worst, worst_reduced), !memcmp(full, reduced, sizeof full), s.steps,
           r.steps, s.rhs_evals, r.rhs_evals);
    return 0;
}
