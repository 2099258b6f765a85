#include "ode_dopri5.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* Butcher tableau of Dormand and Prince (1980). */
static const double C2 = 1.0 / 5, C3 = 3.0 / 10, C4 = 4.0 / 5, C5 = 8.0 / 9;
static const double A21 = 1.0 / 5;
static const double A31 = 3.0 / 40, A32 = 9.0 / 40;
static const double A41 = 44.0 / 45, A42 = -56.0 / 15, A43 = 32.0 / 9;
static const double A51 = 19372.0 / 6561, A52 = -25360.0 / 2187, A53 = 64448.0 / 6561, A54 = -212.0 / 729;
static const double A61 = 9017.0 / 3168, A62 = -355.0 / 33, A63 = 46732.0 / 5247, A64 = 49.0 / 176,
                    A65 = -5103.0 / 18656;
static const double A71 = 35.0 / 384, A73 = 500.0 / 1113, A74 = 125.0 / 192, A75 = -2187.0 / 6784,
                    A76 = 11.0 / 84;
/* Difference between the 5th and the embedded 4th order weights. */
static const double E1 = 71.0 / 57600, E3 = -71.0 / 16695, E4 = 71.0 / 1920, E5 = -17253.0 / 339200,
                    E6 = 22.0 / 525, E7 = -1.0 / 40;

/* Controller constants of Hairer's DOPRI5. */
static const double SAFETY = 0.9, FAC_MIN = 0.2, FAC_MAX = 10.0, BETA = 0.04;

void ode_init(OdeSolver *s, double rtol, double atol) {
    memset(s, 0, sizeof *s);
    s->dim = ODE_DIM;
    s->rtol = rtol;
    s->atol = atol;
    s->err_old = 1e-4;
    s->err_old_beta = pow(s->err_old, BETA);
}

static int all_finite(const double *v, int n) {
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static double error_scale(const OdeSolver *s, double a, double b) {
    a = fabs(a);
    b = fabs(b);
    return s->atol + s->rtol * (a > b ? a : b);  /* not fmax: that is a libm call in the hot loop */
}

/* Starting step from the size of y and y' (Hairer's heuristic, one extra evaluation). */
static double initial_step(OdeSolver *s, OdeRhs f, void *ctx, double t, const double *y, const double *f0,
                           double span) {
    const int n = ODE_DIM;
    double d0 = 0, d1 = 0, y1[ODE_DIM], f1[ODE_DIM];
    for (int i = 0; i < n; i++) {
        double sc = error_scale(s, y[i], y[i]);
        d0 += (y[i] / sc) * (y[i] / sc);
        d1 += (f0[i] / sc) * (f0[i] / sc);
    }
    d0 = sqrt(d0 / n);
    d1 = sqrt(d1 / n);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = fmin(h0, span);  /* only for the trial evaluation below */
    for (int i = 0; i < n; i++) y1[i] = y[i] + h0 * f0[i];
    f(ctx, t + h0, y1, f1);
    s->rhs_evals++;
    double d2 = 0;
    for (int i = 0; i < n; i++) {
        double sc = error_scale(s, y[i], y[i]);
        double di = (f1[i] - f0[i]) / sc;
        d2 += di * di;
    }
    d2 = sqrt(d2 / n) / h0;
    double dmax = fmax(d1, d2);
    double h1 = (dmax <= 1e-15) ? fmax(1e-6, h0 * 1e-3) : pow(0.01 / dmax, 1.0 / 5);
    /* Not cut to the span: a short first communication step must not shrink the steps after it. */
    return fmin(100 * fmax(h0, 1e-6), h1);
}

OdeStatus ode_integrate(OdeSolver *s, OdeRhs f, void *ctx, double *t_io, double *y, double t_end,
                        long max_steps, int rhs_unchanged) {
    const int n = ODE_DIM;
    double k1[ODE_DIM], k2[ODE_DIM], k3[ODE_DIM], k4[ODE_DIM], k5[ODE_DIM], k6[ODE_DIM], k7[ODE_DIM],
        yt[ODE_DIM], ynew[ODE_DIM];
    double t = *t_io;

    /* The last stage of the previous call is this call's first (FSAL), unless the caller
     * changed the right-hand side (an input) in between. */
    if (rhs_unchanged && s->fsal_valid && s->fsal_t == t) {
        memcpy(k1, s->fsal, sizeof k1);
    } else {
        f(ctx, t, y, k1);
        s->rhs_evals++;
    }
    if (!all_finite(k1, n)) return ODE_NOT_FINITE;
    if (s->h <= 0.0) s->h = initial_step(s, f, ctx, t, y, k1, t_end - t);

    int rejected_last = 0;
    for (long step = 0; t < t_end; step++) {
        if (step >= max_steps) {
            *t_io = t;
            return ODE_TOO_MANY_STEPS;
        }
        double h_min = 16.0 * DBL_EPSILON * fmax(fabs(t), fabs(t_end));
        if (s->h < h_min) {
            *t_io = t;
            return ODE_STEP_TOO_SMALL;
        }
        /* Cut the step to land on t_end, but remember the step the controller wanted. */
        double h = s->h;
        int landing = 0;
        if (t + h >= t_end || t + 1.01 * h >= t_end) {
            h = t_end - t;
            landing = 1;
        }

        for (int i = 0; i < n; i++) yt[i] = y[i] + h * A21 * k1[i];
        f(ctx, t + C2 * h, yt, k2);
        for (int i = 0; i < n; i++) yt[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        f(ctx, t + C3 * h, yt, k3);
        for (int i = 0; i < n; i++) yt[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        f(ctx, t + C4 * h, yt, k4);
        for (int i = 0; i < n; i++)
            yt[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        f(ctx, t + C5 * h, yt, k5);
        for (int i = 0; i < n; i++)
            yt[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        double t_new = landing ? t_end : t + h;
        f(ctx, t_new, yt, k6);
        for (int i = 0; i < n; i++)
            ynew[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        f(ctx, t_new, ynew, k7);  /* first stage of the next step (FSAL) */
        s->rhs_evals += 6;

        double err = 0.0;
        for (int i = 0; i < n; i++) {
            double e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            double r = e / error_scale(s, y[i], ynew[i]);
            err += r * r;
        }
        err = sqrt(err / n);  /* NaN or infinity in any stage or in ynew makes err non-finite */
        if (!isfinite(err)) {
            /* Treat a non-finite trial like a failed error test: retry much smaller. */
            s->h = h * FAC_MIN;
            s->rejected++;
            rejected_last = 1;
            continue;
        }

        double fac11 = pow(err, 0.2 - 0.75 * BETA);
        if (err <= 1.0) {
            /* PI control: h_new = h * safety * err^-(0.2-0.75 beta) * err_old^beta */
            double fac = fac11 / s->err_old_beta / SAFETY;
            fac = fmax(1.0 / FAC_MAX, fmin(1.0 / FAC_MIN, fac));
            double h_new = h / fac;
            if (rejected_last) h_new = fmin(h_new, h);
            /* A step cut short to land is tiny in error for its size: keep it out of the PI memory. */
            if (!landing) {
                s->err_old = fmax(err, 1e-4);
                s->err_old_beta = pow(s->err_old, BETA);
            }
            t = t_new;
            for (int i = 0; i < n; i++) {
                y[i] = ynew[i];
                k1[i] = k7[i];
            }
            s->steps++;
            /* A step cut short to land says little about the next one: keep the wanted size. */
            s->h = landing ? fmax(h_new, s->h) : h_new;
            rejected_last = 0;
        } else {
            s->h = h / fmin(1.0 / FAC_MIN, fac11 / SAFETY);
            s->rejected++;
            rejected_last = 1;
        }
    }
    memcpy(s->fsal, k1, sizeof s->fsal);
    s->fsal_t = t_end;
    s->fsal_valid = 1;
    *t_io = t_end;
    return ODE_OK;
}

const char *ode_status_message(OdeStatus status) {
    switch (status) {
        case ODE_OK: return "ok";
        case ODE_STEP_TOO_SMALL: return "the integrator step fell below its minimum (the solution diverges or is too stiff)";
        case ODE_NOT_FINITE: return "the model produced a non-finite derivative";
        case ODE_TOO_MANY_STEPS: return "the integrator needed more steps than allowed for this communication step";
    }
    return "unknown integrator status";
}
