#include "ode.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* ------------------------------------------------------------------ Dormand-Prince 5(4) */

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
/* Dense output of Dormand-Prince 5(4) (Hairer, Norsett and Wanner, II.6; DOPRI5's CONTD5). */
static const double D1 = -12715105075.0 / 11282082432.0, D3 = 87487479700.0 / 32700410799.0,
                    D4 = -10690763975.0 / 1880347072.0, D5 = 701980252875.0 / 199316789632.0,
                    D6 = -1453857185.0 / 822651844.0, D7 = 69997945.0 / 29380423.0;
static const double SAFETY = 0.9, FAC_MIN = 0.2, FAC_MAX = 10.0, BETA = 0.04, ERR_OLD_MIN = 1e-4;
/* Hairer's DOPRI5 calls a step stiff when h |lambda| > 3.25, its real stability boundary being
 * near 3.3; for the glider's complex heave-pitch pair the controller settles near h |lambda| = 3,
 * so a step above 2.8 is one held by stability. */
static const double STIFF_H_LAMBDA = 2.8;
static const int STIFF_VOTES = 15;
static const int NONSTIFF_VOTES = 6;
/* A Rosenbrock stretch can be futile: on a turning glider's hold the curving track holds its steps
 * near Dormand-Prince's, and it hands back to Dormand-Prince after paying for its Jacobians. A
 * stretch that ends held by accuracy without a step ROS_GAIN times the one at which Dormand-Prince
 * went stiff is futile; from the second futile one in a row on, each doubles the stability votes the
 * next hand-over needs (up to 2^(FUTILE_MAX - 1) times); a stretch that steps further (a hold flown
 * straight) clears them. (Counting the first too cost the paper's hour 4 % more steps: its glides
 * have single short stretches; from the second on, the paper's and the trapezoid's hours are
 * unchanged.) */
static const double ROS_GAIN = 4.0;
static const int FUTILE_MAX = 7;

/* ------------------------------------------------------------------ ROS34PW2 */

#define STAGES 4
static const double GAMMA = 4.3586652150845900e-01;
static const double RA[STAGES][STAGES] = {
    {0, 0, 0, 0},
    {8.7173304301691801e-01, 0, 0, 0},
    {8.4457060015369423e-01, -1.1299064236484185e-01, 0, 0},
    {0, 0, 1.0, 0},
};
static const double RG[STAGES][STAGES] = {
    {0, 0, 0, 0},
    {-8.7173304301691801e-01, 0, 0, 0},
    {-9.0338057013044082e-01, 5.4180672388095326e-02, 0, 0},
    {2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01, 0},
};
static const double RB[STAGES] = {2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00,
                                  4.3586652150845900e-01};
static const double RB_EMBEDDED[STAGES] = {3.7810903145819369e-01, -9.6042292212423178e-02, 5.0e-01,
                                           2.1793326075422950e-01};
static const double ROS_FAC_MAX = 6.0;
/* A W-method keeps its order with an old Jacobian; a fresh one this often keeps it stable. */
static const int JACOBIAN_MAX_AGE = 20;
static const int ACCURACY_VOTES = 3;
static const double ACCURACY_GROWTH = 1.2;
/* The Rosenbrock method's error estimate is of its embedded second-order solution, and its steps
 * are long: held to the plain tolerance, its steps through the end of a transient (before a hold)
 * left 40 times the position error of the Dormand-Prince steps around them. Weighted so, both
 * methods keep the position to about the tolerance over an hour (bench/run.py's work-precision). */
static const double ROS_ERROR_WEIGHT = 100.0;
/* So weighted, the Rosenbrock method's first step after Dormand-Prince's stiff ones is about 0.4 of
 * theirs (the full step was rejected twice at nearly every hand-over). */
static const double ROS_FIRST_STEP = 0.4;

/* ------------------------------------------------------------------ out of the plane */

/* On a climb's hold a turning glider has a lightly damped roll-and-yaw mode (about -0.8 +- 4.7i per
 * second): Dormand-Prince, its steps at the stability limit, keeps it alive at about the tolerance,
 * and the Rosenbrock method that takes over must follow it in steps of a tenth of a second. So out of
 * the plane the hand-over first lets Dormand-Prince fly DAMP_STEPS steps at DAMP_FACTOR of its
 * stiff step, where the mode decays as it does in the water; the Rosenbrock method then steps over
 * the hold. */
static const int DAMP_STEPS = 10;
static const double DAMP_FACTOR = 0.7;

/* Lobatto's 5-point rule (order 8) for the quadrature unknowns over a Rosenbrock step: its nodes on
 * [0, 1], LOBATTO_A[k][l] the integral from 0 to node k of the Lagrange polynomial of node l (the last
 * row the rule's weights), LOBATTO_MONO[j][l] that polynomial's coefficient of theta^j. */
static const double LOBATTO_NODES[5] = {0.0, 0.17267316464601143, 0.5, 0.8273268353539885, 1.0};
static const double LOBATTO_A[5][5] = {
    {0, 0, 0, 0, 0},
    {0.067728432186156901, 0.11974476934341169, -0.021735721866558113, 0.010635824225415492, -0.0037001392424145306},
    {0.040625000000000001, 0.30318418332304276, 0.17777777777777778, -0.030961961100820556, 0.0093749999999999997},
    {0.053700139242414534, 0.26158639799680672, 0.37729127742211366, 0.15247745287881054, -0.017728432186156898},
    {0.05, 0.2722222222222222, 0.35555555555555557, 0.2722222222222222, 0.05},
};
static const double LOBATTO_MONO[5][5] = {
    {1, 0, 0, 0, 0},
    {-10, 13.51300497744848, -5.333333333333333, 2.8203283558848535, -1},
    {30, -56.872348265678774, 42.666666666666664, -24.794318400987894, 9},
    {-35, 76.026009954896963, -74.666666666666671, 54.640656711769708, -21},
    {14, -32.666666666666664, 37.333333333333336, -32.666666666666664, 14},
};
/* The error estimate, from the rate's interpolants of three degrees on the step's nodes: the quartic
 * through all five (the rule's), the cubic through 0, a, b, 1 and the quadratic through 0, 1/2, 1.
 * LOBATTO_E4[k][l] (LOBATTO_E3) is the integral from 0 to k/8 of node l's Lagrange polynomial of the
 * quartic less the cubic's (the cubic's less the quadratic's). The largest of the integrals' differences,
 * d4 and d3, shrink as the terms of a convergent series in h: the quartic's error is taken as
 * d4 (d4 / d3), the next term at their ratio (at most d4, the cubic's own error). Conservative: on a
 * steady turn the track is 30 to 100 times closer than it asks (tests/c/ode_quadrature.c). */
#define E_POINTS 8
static const double LOBATTO_E4[E_POINTS][5] = {
    {-0.0068318684895833336, 0.015941026475694446, -0.018218315972222222, 0.015941026475694446, -0.0068318684895833336},
    {-0.0037760416666666667, 0.0088107638888888888, -0.010069444444444445, 0.0088107638888888888, -0.0037760416666666667},
    {0.022961425781249999, -0.053576660156249997, 0.061230468750000003, -0.053576660156249997, 0.022961425781249999},
    {0.066666666666666666, -0.15555555555555556, 0.17777777777777778, -0.15555555555555556, 0.066666666666666666},
    {0.11037190755208333, -0.2575344509548611, 0.29432508680555558, -0.2575344509548611, 0.11037190755208333},
    {0.13710937500000001, -0.31992187500000002, 0.36562499999999998, -0.31992187500000002, 0.13710937500000001},
    {0.14016520182291667, -0.32705213758680557, 0.3737738715277778, -0.32705213758680557, 0.14016520182291667},
    {0.13333333333333333, -0.31111111111111112, 0.35555555555555557, -0.31111111111111112, 0.13333333333333333},
};
static const double LOBATTO_E3[E_POINTS][5] = {
    {-0.03167724609375, 0.05704393439473171, -0.028645833333333332, -0.0069137260613983788, 0.01019287109375},
    {-0.1005859375, 0.18512443645254489, -0.10416666666666667, -0.0028327697858782294, 0.0224609375},
    {-0.17523193359375, 0.33141187987376808, -0.2109375, 0.037728745126231936, 0.01702880859375},
    {-0.234375, 0.45873973887859831, -0.33333333333333331, 0.124593594454735, -0.015625},
    {-0.26702880859375, 0.54560458820710145, -0.45572916666666669, 0.25192145345956529, -0.07476806640625},
    {-0.2724609375, 0.58616610311921158, -0.5625, 0.39820889688078842, -0.1494140625},
    {-0.26019287109375, 0.59024705939473177, -0.63802083333333337, 0.5262893989386016, -0.21832275390625},
    {-0.25, 0.58333333333333337, -0.66666666666666663, 0.58333333333333337, -0.25},
};

/* ------------------------------------------------------------------ shared */

void ode_init(OdeSolver *s, double rtol, double atol) {
    memset(s, 0, sizeof *s);
    s->dim = s->jacobian_n = s->ahead_n = ODE_DIM;
    s->rtol = rtol;
    s->atol = atol;
    s->method = ODE_DOPRI5;
    s->err_old = 1e-4;
    s->err_old_beta = pow(s->err_old, BETA);
    s->jacobian_age = -1;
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
static double initial_step(OdeSolver *s, int n, OdeRhs f, void *ctx, double t, const double *y, const double *f0,
                           double span) {
    double d0 = 0, d1 = 0, y1[ODE_DIM], f1[ODE_DIM];
    memcpy(y1, y, sizeof y1);
    for (int i = 0; i < n; i++) {
        double sc = error_scale(s, y[i], y[i]);
        d0 += (y[i] / sc) * (y[i] / sc);
        d1 += (f0[i] / sc) * (f0[i] / sc);
    }
    d0 = sqrt(d0 / ODE_NORM_DIM);
    d1 = sqrt(d1 / ODE_NORM_DIM);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = fmin(h0, span);  /* only for the trial evaluation below */
    for (int i = 0; i < n; i++) y1[i] = y[i] + h0 * f0[i];
    f(ctx, s->side, t + h0, y1, f1);
    s->rhs_evals++;
    double d2 = 0;
    for (int i = 0; i < n; i++) {
        double di = (f1[i] - f0[i]) / error_scale(s, y[i], y[i]);
        d2 += di * di;
    }
    d2 = sqrt(d2 / ODE_NORM_DIM) / h0;
    double dmax = fmax(d1, d2);
    double h1 = (dmax <= 1e-15) ? fmax(1e-6, h0 * 1e-3) : pow(0.01 / dmax, 1.0 / 5);
    /* Not cut to the span: a short first communication step must not shrink the steps after it. */
    return fmin(100 * fmax(h0, 1e-6), h1);
}

/* One Dormand-Prince step from (t, y) with k1 = f(t, y): ynew, k7 = f(t_new, ynew), the error
 * norm, and the estimate of h |lambda| (0 if it cannot be formed); the step's continuous extension
 * into dense unless it is NULL (only a step that ends past t_end needs it). */
static double dopri5_step(OdeSolver *s, int n, OdeRhs f, void *ctx, double t, double t_new, double h, const double *y,
                          const double *k1, double *ynew, double *k7, double *h_lambda, double dense[5][ODE_DIM]) {
    double k2[ODE_DIM], k3[ODE_DIM], k4[ODE_DIM], k5[ODE_DIM], k6[ODE_DIM], yt[ODE_DIM];
    for (int i = n; i < ODE_DIM; i++) yt[i] = ynew[i] = y[i];  /* outside the call's subspace: constant */
    for (int i = 0; i < n; i++) yt[i] = y[i] + h * A21 * k1[i];
    f(ctx, s->side, t + C2 * h, yt, k2);
    for (int i = 0; i < n; i++) yt[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
    f(ctx, s->side, t + C3 * h, yt, k3);
    for (int i = 0; i < n; i++) yt[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
    f(ctx, s->side, t + C4 * h, yt, k4);
    for (int i = 0; i < n; i++) yt[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
    f(ctx, s->side, t + C5 * h, yt, k5);
    for (int i = 0; i < n; i++)
        yt[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
    f(ctx, s->side, t_new, yt, k6);
    for (int i = 0; i < n; i++)
        ynew[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
    f(ctx, s->side, t_new, ynew, k7);  /* first stage of the next step (FSAL) */
    s->rhs_evals += 6;
    double err = 0.0, num = 0.0, den = 0.0;
    for (int i = 0; i < n; i++) {
        double e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        double r = e / error_scale(s, y[i], ynew[i]);
        err += r * r;
        num += (k7[i] - k6[i]) * (k7[i] - k6[i]);
        den += (ynew[i] - yt[i]) * (ynew[i] - yt[i]);
    }
    *h_lambda = den > 0.0 ? h * sqrt(num / den) : 0.0;
    for (int i = 0; i < n && dense; i++) {
        double ydiff = ynew[i] - y[i], bspl = h * k1[i] - ydiff;
        dense[0][i] = y[i];
        dense[1][i] = ydiff;
        dense[2][i] = bspl;
        dense[3][i] = ydiff - h * k7[i] - bspl;
        dense[4][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
    return sqrt(err / ODE_NORM_DIM);  /* NaN or infinity anywhere makes it non-finite */
}

/* The call's unknowns' columns and rows (n: all, or the subspace's; the others multiply exact zeros). */
static void forward_jacobian(OdeSolver *s, int n, int lateral, OdeRhs f, void *ctx, double t, const double *y,
                             const double *f0) {
    /* Which rates move with which unknowns is read off f at the point itself, evaluated afresh: f0 may be the
     * last call's, and a master that sets an input again at each point (the value its ramp already had, to
     * rounding) rebases the input's ramp, so that f0 and the perturbed rates differ in their last bits even
     * where no rate depends on the unknown. Those bits made passive unknowns active and ended the quadrature:
     * a 500 s turn with its rudder ramp set again at every point took 438 steps instead of 255. The values
     * stay those from f0 (a W-method takes any Jacobian): a flight whose f0 is this f flies as before, to the bit. */
    double yp[ODE_DIM], fp[ODE_DIM], fm[ODE_DIM], f_here[ODE_DIM];
    signed char moves[ODE_DIM][ODE_DIM];
    f(ctx, s->side, t, y, f_here);
    s->rhs_evals++;
    memcpy(yp, y, sizeof yp);
    for (int j = 0; j < n; j++) {
        double delta = sqrt(DBL_EPSILON) * fmax(fabs(y[j]), 1.0);
        yp[j] = y[j] + delta;
        f(ctx, s->side, t, yp, fp);
        for (int i = 0; i < n; i++) moves[i][j] = fp[i] != f_here[i];
        if (ODE_CENTRAL_DIFFERENCE(j)) {
            yp[j] = y[j] - delta;
            f(ctx, s->side, t, yp, fm);
            s->rhs_evals++;
            for (int i = 0; i < n; i++) s->jacobian[i][j] = (fp[i] - fm[i]) / (2.0 * delta);
        } else {
            for (int i = 0; i < n; i++) s->jacobian[i][j] = (fp[i] - f0[i]) / delta;
        }
        yp[j] = y[j];
    }
    s->rhs_evals += n;
    s->jacobian_age = 0;
    s->jacobian_n = n;
    s->w_h = 0.0;
    /* the active columns (f depends on that unknown) and the passive ones, for factor_w */
    int n_active = 0, n_passive = 0;
    signed char self_only[ODE_DIM];
    int n_self_only = 0;
    for (int j = 0; j < n; j++) {
        int zero = 1, own = 1;
        for (int i = 0; i < n; i++) {
            if (moves[i][j]) zero = 0;
            if (i != j && moves[j][i]) own = 0;
        }
        if (zero) s->w_passive[n_passive++] = (signed char)j;
        else if (own) self_only[n_self_only++] = (signed char)j;
        else s->w_active[n_active++] = (signed char)j;
    }
    /* The active unknowns whose rate depends on themselves alone (the tank's and the battery's servo
     * laws) last: no pivot row is then ever subtracted from theirs, so each is solved exactly as its own
     * row says. Among the others a pivot could fill such a row in, and the round-off of that fill left
     * a battery at rest at an offset of 1e-26 m, which its law then decays into subnormal numbers,
     * each operation on them a hundred times dearer. (In the plane they are last already.) */
    for (int k = 0; k < n_self_only; k++) s->w_active[n_active++] = self_only[k];
    s->w_n_active = n_active;
    /* The quadrature unknowns, out of the plane only (the plane's steps stay the 2-D model's): add an
     * unknown while the only rates that depend on it are other quadrature unknowns' (not its own);
     * each added one's level is 1 + the highest of those its own rate depends on. */
    memset(s->quadrature, 0, sizeof s->quadrature);
    s->quadrature_sweeps = 0;
    for (int changed = n == ODE_DIM; changed;) {  /* (in a reduced call the subspace's own x and z are not) */
        changed = 0;
        for (int j = 0; j < n; j++) {
            int only = !s->quadrature[j];
            for (int i = 0; i < n && only; i++)
                if (moves[i][j] && (i == j || !s->quadrature[i])) only = 0;
            if (only) s->quadrature[j] = 1, changed = 1;
        }
    }
    for (int pass = 0; pass < n; pass++)  /* the levels: a longest path, at most n passes */
        for (int i = 0; i < n; i++) {
            if (!s->quadrature[i]) continue;
            int level = 1;
            for (int j = 0; j < n; j++)
                if (s->quadrature[j] && moves[i][j] && s->quadrature[j] + 1 > level) level = s->quadrature[j] + 1;
            s->quadrature[i] = (signed char)level;
            if (level > s->quadrature_sweeps) s->quadrature_sweeps = level;
        }
    /* Out of the plane quadrature_step replaces the Rosenbrock method's values of the quadrature unknowns,
     * and no other rate depends on them: they leave W's factored block (the heading, the one in it) for the
     * passive rows. W and J v then use one matrix, J without their columns, as a W-method may. */
    if (lateral && s->quadrature_sweeps > 0) {
        int kept = 0;
        for (int k = 0; k < n_active; k++) {
            int j = s->w_active[k];
            if (s->quadrature[j]) s->w_passive[n_passive++] = (signed char)j;
            else s->w_active[kept++] = (signed char)j;
        }
        s->w_n_active = kept;
    }
}

/* Factor W = I - h gamma J into s->w_lu; 0 if W is singular. Only the block of the unknowns f
 * depends on (the active columns of J) is factored, LU with partial pivoting; the other columns
 * of W are unit vectors, so their unknowns follow from their rows (see solve). */
static int factor_w(OdeSolver *s, double h) {
    int n = s->w_n_active;
    double (*lu)[ODE_DIM] = s->w_lu;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) lu[i][j] = (i == j) - h * GAMMA * s->jacobian[s->w_active[i]][s->w_active[j]];
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(lu[i][k]) > fabs(lu[p][k])) p = i;
        s->w_pivot[k] = (signed char)p;
        if (!(fabs(lu[p][k]) > 0.0)) {
            s->w_h = 0.0;
            return 0;
        }
        for (int j = 0; j < n && p != k; j++) {
            double tmp = lu[k][j];
            lu[k][j] = lu[p][j];
            lu[p][j] = tmp;
        }
        s->w_inv_diag[k] = 1.0 / lu[k][k];
        for (int i = k + 1; i < n; i++) {
            if (lu[i][k] == 0.0) continue;  /* nothing to eliminate (a servo law's row, a decoupled unknown) */
            double m = lu[i][k] *= s->w_inv_diag[k];
            for (int j = k + 1; j < n; j++) lu[i][j] -= m * lu[k][j];
        }
    }
    s->w_h = h;
    return 1;
}

/* b := W^-1 b over the call's n_all unknowns: the active ones from the factors, then each passive one
 * from its own row, x_p = b_p + h gamma J_pa x_a. factor_w swaps whole rows (its multipliers with
 * them), so its L is that of the rows in their final order: every interchange is applied to b first
 * (as LAPACK's getrs does), then the two triangular solves. */
static void solve(const OdeSolver *s, int n_all, double *b) {
    int n = s->w_n_active;
    double x[ODE_DIM];
    for (int i = 0; i < n; i++) x[i] = b[s->w_active[i]];
    for (int k = 0; k < n; k++) {
        int p = s->w_pivot[k];
        double tmp = x[p];
        x[p] = x[k];
        x[k] = tmp;
    }
    for (int k = 0; k < n; k++)
        for (int i = k + 1; i < n; i++) x[i] -= s->w_lu[i][k] * x[k];
    for (int i = n - 1; i >= 0; i--) {
        for (int j = i + 1; j < n; j++) x[i] -= s->w_lu[i][j] * x[j];
        x[i] *= s->w_inv_diag[i];
    }
    for (int i = 0; i < n; i++) b[s->w_active[i]] = x[i];
    for (int z = n; z < n_all; z++) {
        int row = s->w_passive[z - n];
        double sum = 0.0;
        for (int i = 0; i < n; i++) sum += s->jacobian[row][s->w_active[i]] * x[i];
        b[row] += s->w_h * GAMMA * sum;
    }
}

/* One ROS34PW2 step (Hairer and Wanner's form, Solving ODEs II, IV.7):
 * (I - h gamma J) k_i = h f(t + c_i h, y + sum_j A_ij k_j) + h J sum_j G_ij k_j + h^2 gamma_i f_t.
 * Returns the error norm, or NaN if W is singular. */
static double ros34pw2_step(OdeSolver *s, int n, int lateral, OdeRhs f, void *ctx, double t, double h, const double *y,
                            const double *f0, const double *ft, double *ynew) {
    double k[STAGES][ODE_DIM], yt[ODE_DIM];
    if (s->w_h != h && !factor_w(s, h)) return NAN;
    for (int i = n; i < ODE_DIM; i++) ynew[i] = y[i];  /* outside the call's subspace: constant */
    for (int st = 0; st < STAGES; st++) {
        double c = 0.0, g = GAMMA, jv_in[ODE_DIM] = {0};
        memcpy(yt, y, sizeof yt);
        for (int j = 0; j < st; j++) {
            c += RA[st][j];
            g += RG[st][j];
            for (int i = 0; i < n; i++) {
                yt[i] += RA[st][j] * k[j][i];
                jv_in[i] += RG[st][j] * k[j][i];
            }
        }
        if (st == 0) {
            memcpy(k[0], f0, sizeof k[0]);
        } else {
            f(ctx, s->side, t + c * h, yt, k[st]);
            s->rhs_evals++;
        }
        for (int i = 0; i < n; i++) {
            double jv = 0.0;  /* J jv_in over the active columns: the others are zero */
            for (int a = 0; a < s->w_n_active && st > 0; a++) jv += s->jacobian[i][s->w_active[a]] * jv_in[s->w_active[a]];
            k[st][i] = h * (k[st][i] + jv) + h * h * g * ft[i];
        }
        solve(s, n, k[st]);
    }
    double err = 0.0;
    for (int i = 0; i < n; i++) {
        double y1 = y[i], e = 0.0;
        for (int st = 0; st < STAGES; st++) {
            y1 += RB[st] * k[st][i];
            e += (RB[st] - RB_EMBEDDED[st]) * k[st][i];
        }
        ynew[i] = y1;
        if (lateral && s->quadrature[i]) continue;  /* their error: quadrature_step's */
        double r = e / error_scale(s, y[i], y1);
        err += r * r;
    }
    return ROS_ERROR_WEIGHT * sqrt(err / ODE_NORM_DIM);
}

/* ------------------------------------------------------------------ switching points */

/* Cubic Hermite interpolant on [t0, t0 + h] from y and f at both ends, at t0 + theta h. Third
 * order, the order of the Rosenbrock method, and ample to place a kink: missing it by dt costs
 * only a local error of order dt^2 times the jump in the second derivative. */
static void hermite(int n, double theta, double h, const double *y0, const double *f0, const double *y1,
                    const double *f1, double *out) {
    double t2 = theta * theta, t3 = t2 * theta;
    double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + theta, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
    for (int i = 0; i < n; i++) out[i] = h00 * y0[i] + h * h10 * f0[i] + h01 * y1[i] + h * h11 * f1[i];
}

/* The same interpolant in the form of Dormand-Prince's continuous extension (its first four
 * coefficients are the cubic Hermite's), so that dense_output serves both methods: the Rosenbrock
 * method's steps go past t_end too. Third order, the method's own. */
static void hermite_form(int n, double h, const double *y0, const double *f0, const double *y1, const double *f1,
                         double dense[5][ODE_DIM]) {
    for (int i = 0; i < n; i++) {
        double ydiff = y1[i] - y0[i], bspl = h * f0[i] - ydiff;
        dense[0][i] = y0[i];
        dense[1][i] = ydiff;
        dense[2][i] = bspl;
        dense[3][i] = ydiff - h * f1[i] - bspl;
        dense[4][i] = 0.0;
    }
}

/* sum over the step's five nodes l of w[l] times unknown i's rate there */
static double at_nodes(const double w[5], double rate[5][ODE_DIM], int i) {
    double sum = w[0] * rate[0][i];
    for (int l = 1; l < 5; l++) sum += w[l] * rate[l][i];
    return sum;
}

/* The quadrature unknowns over an accepted Rosenbrock step of the others: Lobatto's 5-point rule on
 * the cubic Hermite interpolant of the others' step (the method's, third order), in one sweep per
 * level (a level's rates are exact once the levels below are: the heading's first, then x' and y',
 * which turn with it). Replaces their values in ynew and f_new (f at the final ynew), keeps their
 * continuous extension, and returns their error ratio: the estimate (see LOBATTO_E4) against the
 * absolute tolerance, weighted as the Rosenbrock method's, so that the track is held to about the
 * tolerance in metres whatever its size (the relative scale of a position of 1 km is 1 mm). */
static double quadrature_step(OdeSolver *s, OdeRhs f, void *ctx, double t, double h, const double *y,
                              const double *f0, double *ynew, double *f_new) {
    enum { n = ODE_DIM };
    double node_y[5][ODE_DIM], rate[5][ODE_DIM];
    memcpy(rate[0], f0, sizeof rate[0]);
    memcpy(rate[4], f_new, sizeof rate[4]);
    for (int k = 1; k < 4; k++) hermite(n, LOBATTO_NODES[k], h, y, f0, ynew, f_new, node_y[k]);
    for (int sweep = 0; sweep < s->quadrature_sweeps; sweep++) {
        if (sweep > 0) {
            f(ctx, s->side, t + h, ynew, rate[4]);
            s->rhs_evals++;
        }
        for (int k = 1; k < 4; k++) f(ctx, s->side, t + LOBATTO_NODES[k] * h, node_y[k], rate[k]);
        s->rhs_evals += 3;
        for (int i = 0; i < n; i++) {
            if (!s->quadrature[i]) continue;
            for (int k = 1; k < 4; k++) node_y[k][i] = y[i] + h * at_nodes(LOBATTO_A[k], rate, i);
            ynew[i] = y[i] + h * at_nodes(LOBATTO_A[4], rate, i);
        }
    }
    /* f at the final ynew: the last sweep changed only the highest level, on which no rate depends */
    memcpy(f_new, rate[4], sizeof rate[4]);
    double worst = 0.0;
    for (int i = 0; i < n; i++) {
        if (!s->quadrature[i]) continue;
        double d4 = 0.0, d3 = 0.0;
        for (int k = 0; k < E_POINTS; k++) {
            d4 = fmax(d4, fabs(at_nodes(LOBATTO_E4[k], rate, i)));
            d3 = fmax(d3, fabs(at_nodes(LOBATTO_E3[k], rate, i)));
        }
        double r = h * (d4 < d3 ? d4 * (d4 / d3) : d4) / s->atol;
        if (!(r <= worst)) worst = r;  /* NaN propagates */
        for (int j = 0; j < 5; j++) s->q_dense[j][i] = h * at_nodes(LOBATTO_MONO[j], rate, i) / (j + 1);
    }
    return ROS_ERROR_WEIGHT * worst;
}

/* The side of a switching function's zero that value is on. */
static signed char side_of(double value) { return value < 0.0 ? -1 : 1; }

/* The earliest zero of a switching function in (t0, t0 + h) on the step's interpolant, by the
 * Illinois variant of regula falsi: returns the bracket's end on the side held in the step, and
 * sets *which to the function; t0 + h and *which = -1 if none left its side. */
static double locate_switch(const OdeSolver *s, int n, int n_g, OdeSwitching g, void *ctx, double t0, double h, const double *y0,
                            const double *f0, const double *y1, const double *f1, const double *g0, const double *g1,
                            int *which) {
    double best = 1.0, yt[ODE_DIM], gt[ODE_N_SWITCHES];
    *which = -1;
    memcpy(yt, y0, sizeof yt);  /* outside the call's subspace: constant */
    for (int i = 0; i < n_g; i++) {
        if (side_of(g1[i]) == s->side[i]) continue;
        /* the start is on the held side, within round-off if the step starts on the zero */
        double a = 0.0, b = 1.0, ga = side_of(g0[i]) == s->side[i] ? g0[i] : s->side[i] * DBL_MIN, gb = g1[i];
        int side = 0;
        for (int iter = 0; iter < 60 && (b - a) * h > 4 * DBL_EPSILON * fmax(fabs(t0), 1.0); iter++) {
            double c = (a * gb - b * ga) / (gb - ga);
            if (!(c > a && c < b)) c = 0.5 * (a + b);
            hermite(n, c, h, y0, f0, y1, f1, yt);
            g(ctx, t0 + c * h, yt, n_g, gt);
            double gc = gt[i];
            if (side_of(gc) != s->side[i]) {  /* the zero is in [a, c] */
                b = c;
                gb = gc;
                if (side == -1) ga *= 0.5;
                side = -1;
            } else {
                a = c;
                ga = gc;
                if (side == 1) gb *= 0.5;
                side = 1;
            }
        }
        if (a < best) {
            best = a;
            *which = i;
        }
    }
    return t0 + best * h;
}

/* ------------------------------------------------------------------ the driver */

/* y(t) on the continuous extension of the last Dormand-Prince step. */
static void dense_output(const OdeSolver *s, int n, double t, double *out) {
    double theta = (t - s->dense_t0) / s->dense_h, theta1 = 1.0 - theta;
    for (int i = 0; i < n; i++)
        out[i] = s->dense[0][i] + theta * (s->dense[1][i] + theta1 * (s->dense[2][i] + theta * (s->dense[3][i] +
                                                                                                 theta1 * s->dense[4][i])));
    for (int i = 0; i < n && s->dense_quadrature; i++)
        if (s->quadrature[i])
            out[i] = s->dense[0][i] + theta * (s->q_dense[0][i] + theta * (s->q_dense[1][i] + theta * (s->q_dense[2][i] +
                                               theta * (s->q_dense[3][i] + theta * s->q_dense[4][i]))));
}

/* ode_integrate over the first n unknowns and n_g switching functions: all, or the subspace's. Inline,
 * so that each dimension gets its own code, with loops of known length. */
static inline OdeStatus integrate(OdeSolver *s, const int n, const int n_g, OdeRhs f, OdeSwitching g, void *ctx,
                                  double *t_io, double *y_io, double t_end, long max_steps, int rhs_unchanged,
                                  int rhs_autonomous) {
    double f0[ODE_DIM], f_new[ODE_DIM], ynew[ODE_DIM], ft[ODE_DIM], y[ODE_DIM];
    double g0[ODE_N_SWITCHES] = {0}, g1[ODE_N_SWITCHES] = {0};
    double t = *t_io;
    /* A Jacobian of the other dimension lacks columns, or has more: formed again. */
    if (s->jacobian_n != n) s->jacobian_age = -1;

    if (rhs_unchanged && s->ahead && s->ahead_n == n && s->t_ahead > t && s->dense_t0 <= t && s->fsal_valid &&
        s->fsal_t == s->t_ahead) {
        /* The last step went past the last t_end and f is the same: go on from where it ended. */
        t = s->t_ahead;
        memcpy(y, s->y_ahead, sizeof y);
        memcpy(f0, s->fsal, sizeof f0);
        if (g) g(ctx, t, y, n_g, g0);
    } else {
        memcpy(y, y_io, sizeof y);
        s->ahead = 0;
        /* Each switching function's side from its sign here. One that changed since the last call
         * (an input jumped) puts f on another branch, and the Jacobian with it. */
        int same_branch = 1;
        if (g) {  /* every function's, so that f's branch is right outside the call's subspace too */
            g(ctx, t, y, ODE_N_SWITCHES, g0);
            for (int i = 0; i < ODE_N_SWITCHES; i++) {
                if (s->side[i] != side_of(g0[i])) same_branch = 0;
                s->side[i] = side_of(g0[i]);
            }
        } else {
            memset(s->side, 0, sizeof s->side);
        }
        /* The last evaluation of the previous call is this call's first (FSAL), unless the caller
         * changed the right-hand side (an input's value or slope: a corner) in between: a restart. */
        if (rhs_unchanged && same_branch && s->fsal_valid && s->fsal_t == t) {
            memcpy(f0, s->fsal, sizeof f0);
        } else {
            f(ctx, s->side, t, y, f0);
            s->rhs_evals++;
        }
        if (!same_branch || (!g && !rhs_unchanged)) s->jacobian_age = -1;
        if (!all_finite(f0, n)) return ODE_NOT_FINITE;
        /* A corner: the step wanted on the old input (a hold's, minutes long) says little about the
         * new one; start from at most the communication step. */
        if (!rhs_unchanged && s->h > t_end - t) s->h = t_end - t;
        if (s->h <= 0.0) s->h = initial_step(s, n, f, ctx, t, y, f0, t_end - t);
    }

    /* Out of the subspace (the glider out of its vertical plane): a rate past ODE_SUB_DIM is not 0 at the
     * call's start. Only then do the damping before a hand-over and the quadrature unknowns apply, so
     * that a full call that stays in the subspace takes the reduced call's steps, to the bit. */
    int lateral = 0;
    for (int i = ODE_SUB_DIM; i < n; i++)
        if (f0[i] != 0.0) lateral = 1;
    int rejected_last = 0;
    int ft_valid = 0;  /* ft belongs to the current (t, y) */
    double t_switch = INFINITY;  /* a located kink ahead, to land on */
    int switch_which = -1;
    double t_flipped = NAN;      /* where a side was last changed without a step (at most once per point) */
    for (long step = 0; t < t_end; step++) {
        if (step >= max_steps || s->h < 16.0 * DBL_EPSILON * fmax(fabs(t), fabs(t_end))) {
            *t_io = t;
            memcpy(y_io, y, sizeof y);
            s->ahead = 0;
            s->fsal_valid = 0;
            return step >= max_steps ? ODE_TOO_MANY_STEPS : ODE_STEP_TOO_SMALL;
        }
        double h_min = 16.0 * DBL_EPSILON * fmax(fabs(t), fabs(t_end));
        /* Cut the step to land on a kink, but remember the step the controller wanted. Neither method
         * cuts its steps to land on t_end: they go past it (see OdeSolver). */
        double target = t_switch;
        double h = s->h;
        int landing = 0;
        if (t + 1.01 * h >= target) {
            h = target - t;
            landing = 1;
        }
        double t_new = landing ? target : t + h;
        double err, h_lambda = 0.0, fac, log_err = 0.0;
        int quadrature = 0;  /* this step's quadrature unknowns came from quadrature_step */
        if (s->method == ODE_DOPRI5) {
            err = dopri5_step(s, n, f, ctx, t, t_new, h, y, f0, ynew, f_new, &h_lambda, t_new > t_end ? s->dense : NULL);
            /* one log gives both powers of err the controller needs (pow is twice as dear as exp) */
            log_err = isfinite(err) && err > 0.0 ? log(err) : 0.0;
            double fac11 = isfinite(err) ? (err > 0.0 ? exp((0.2 - 0.75 * BETA) * log_err) : 0.0) : 1.0 / FAC_MIN;
            /* PI control: h_new = h * safety * err^-(0.2-0.75 beta) * err_old^beta; rejected: I only */
            fac = err <= 1.0 ? fmax(FAC_MIN, fmin(FAC_MAX, SAFETY * s->err_old_beta / fac11))
                             : 1.0 / fmin(1.0 / FAC_MIN, fac11 / SAFETY);
        } else {
            /* after a rejection, a Jacobian formed at an earlier point is formed again here; one formed
             * at this very point would come out the same */
            if (s->jacobian_age < 0 || s->jacobian_age >= JACOBIAN_MAX_AGE || (rejected_last && s->jacobian_age > 0))
                forward_jacobian(s, n, lateral, f, ctx, t, y, f0);
            if (!ft_valid) {
                if (rhs_autonomous) {
                    memset(ft, 0, sizeof ft);
                } else {
                    double dt = sqrt(DBL_EPSILON) * fmax(fabs(t), 1.0), fp[ODE_DIM];
                    f(ctx, s->side, t + dt, y, fp);
                    s->rhs_evals++;
                    for (int i = 0; i < n; i++) ft[i] = (fp[i] - f0[i]) / dt;
                }
                ft_valid = 1;
            }
            err = ros34pw2_step(s, n, lateral, f, ctx, t, h, y, f0, ft, ynew);
            if (isfinite(err) && err <= 1.0) {
                f(ctx, s->side, t_new, ynew, f_new);
                s->rhs_evals++;
                if (!all_finite(f_new, n)) err = NAN;
            }
            /* h_new = h * safety * err^(-1/3): the embedded solution is of order 2 */
            fac = isfinite(err) ? fmin(ROS_FAC_MAX, fmax(FAC_MIN, SAFETY * pow(fmax(err, 1e-10), -1.0 / 3.0)))
                                : FAC_MIN;
            quadrature = lateral && s->quadrature_sweeps > 0 && isfinite(err) && err <= 1.0;
            if (quadrature) {
                double err_q = quadrature_step(s, f, ctx, t, h, y, f0, ynew, f_new);
                if (!isfinite(err_q) || !all_finite(ynew, n) || !all_finite(f_new, n)) {
                    err = NAN;
                    fac = FAC_MIN;
                } else {
                    /* the estimate is of order 6 in h */
                    fac = fmin(fac, fmax(FAC_MIN, SAFETY * pow(fmax(err_q, 1e-10), -1.0 / 6.0)));
                    if (err_q > err) err = err_q;
                }
            }
        }
        if (!isfinite(err) || err > 1.0) {  /* rejected, or NaN or infinity anywhere: retry smaller */
            s->h = h * (isfinite(err) ? fac : FAC_MIN);
            s->rejected++;
            rejected_last = 1;
            continue;
        }
        int on_switch = landing && t_new == t_switch;
        if (g && !on_switch) {
            g(ctx, t_new, ynew, n_g, g1);
            int which;
            double t_zero = locate_switch(s, n, n_g, g, ctx, t, h, y, f0, ynew, f_new, g0, g1, &which);
            if (which >= 0 && t_zero - t > h_min) {
                /* A kink inside the step: throw the step away and land on the kink. The step size the
                 * controller wanted stays. */
                t_switch = t_zero;
                switch_which = which;
                continue;
            }
            if (which >= 0 && t_flipped != t) {
                /* The kink is where the step starts (it began on the zero): change side, step again. */
                s->side[which] = (signed char)-s->side[which];
                f(ctx, s->side, t, y, f0);
                s->rhs_evals++;
                s->jacobian_age = -1;
                ft_valid = 0;
                t_flipped = t;
                continue;
            }
        }
        double h_new = h * (rejected_last ? fmin(fac, 1.0) : fac);
        if (s->method == ODE_DOPRI5 && !landing) {
            /* A step cut short to land is tiny in error for its size: keep it out of the PI memory. */
            s->err_old = fmax(err, ERR_OLD_MIN);
            s->err_old_beta = err >= ERR_OLD_MIN ? exp(BETA * log_err) : pow(ERR_OLD_MIN, BETA);
        }
        if (t_new > t_end) {  /* the call's last step: its continuous extension gives y(t_end) */
            if (s->method == ODE_ROS34PW2) hermite_form(n, h, y, f0, ynew, f_new, s->dense);
            s->dense_quadrature = quadrature;
            s->dense_t0 = t;
            s->dense_h = h;
        }
        t = t_new;
        memcpy(y, ynew, sizeof ynew);
        memcpy(f0, f_new, sizeof f0);
        ft_valid = 0;
        s->steps++;
        /* A step cut short to land says little about the next one: keep the wanted size. */
        s->h = landing ? fmax(h_new, s->h) : h_new;
        rejected_last = 0;
        if (on_switch) {
            /* On the kink (within round-off of it): f goes on the other branch from here, and the
             * Rosenbrock method linearizes that branch afresh. */
            g(ctx, t, y, n_g, g0);
            s->side[switch_which] = (signed char)-s->side[switch_which];
            f(ctx, s->side, t, y, f0);
            s->rhs_evals++;
            t_switch = INFINITY;
            s->kinks++;
            s->jacobian_age = -1;
        } else if (g) {
            memcpy(g0, g1, sizeof g0);
        }

        if (s->method == ODE_DOPRI5) {
            /* Hairer's DOPRI5 rule: a stability-held step is a vote; six plain steps in a row reset them */
            if (!landing && h_lambda > STIFF_H_LAMBDA) {
                s->stiff_votes++;
                s->nonstiff_votes = 0;
            } else if (!landing && ++s->nonstiff_votes >= NONSTIFF_VOTES) {
                s->stiff_votes = 0;
            }
            /* held by stability: the Rosenbrock method goes further; out of the plane after DAMP_STEPS
             * steps below the stability limit */
            int votes = STIFF_VOTES << (s->futile > 1 ? s->futile - 1 : 0);
            if (s->damping > 0) {
                /* a step cut short to land on a kink is not one of the damping's: the hand-over below takes the
                 * Rosenbrock method's first step from this step's h (seen: a kink 6e-15 s ahead, a first step
                 * of 2.4e-15 s, below the minimum, and a flight stopped as if it diverged) */
                if (!landing) s->stiff_votes = --s->damping == 0 ? votes : 0;
                if (s->h > s->h_damp) s->h = s->h_damp;
            } else if (lateral && s->stiff_votes >= votes) {
                s->damping = DAMP_STEPS;
                s->h_stiff = h;
                s->h_damp = s->h = DAMP_FACTOR * h;
                s->stiff_votes = 0;
            }
            if (s->stiff_votes >= votes) {
                s->method = ODE_ROS34PW2;
                if (!lateral) s->h_stiff = h;  /* else the step at which the damping began */
                s->h_ros_max = 0.0;
                s->h = ROS_FIRST_STEP * h;
                s->stiff_votes = 0;
                s->accuracy_votes = 0;
                s->jacobian_age = -1;
            }
        } else {
            s->stiff_steps++;
            s->jacobian_age++;
            /* A vote is a step below h_stiff that is not growing: steps that grow are a transient dying
             * out, which the Rosenbrock method is about to step over. */
            s->accuracy_votes = s->h < s->h_stiff && s->h <= ACCURACY_GROWTH * h ? s->accuracy_votes + 1 : 0;
            s->h_ros_max = fmax(s->h_ros_max, h);
            if (s->accuracy_votes >= ACCURACY_VOTES) {  /* held by accuracy: back to the 5th order */
                if (s->h_ros_max < ROS_GAIN * s->h_stiff) s->futile = s->futile < FUTILE_MAX ? s->futile + 1 : FUTILE_MAX;
                else s->futile = 0;
                s->method = ODE_DOPRI5;
                s->accuracy_votes = 0;
                s->err_old = 1e-4;
                s->err_old_beta = pow(s->err_old, BETA);
            }
        }
    }
    memcpy(s->fsal, f0, sizeof s->fsal);
    s->fsal_t = t;
    s->fsal_valid = 1;
    if (t > t_end) {  /* the last step went past t_end */
        dense_output(s, n, t_end, y_io);
        s->ahead = 1;
        s->ahead_n = n;
        s->t_ahead = t;
        memcpy(s->y_ahead, y, sizeof y);
    } else {
        memcpy(y_io, y, sizeof y);
        s->ahead = 0;
    }
    *t_io = t_end;
    return ODE_OK;
}

OdeStatus ode_integrate(OdeSolver *s, OdeRhs f, OdeSwitching g, void *ctx, double *t_io, double *y_io, double t_end,
                        long max_steps, int rhs_unchanged, int rhs_autonomous, int reduced) {
    if (reduced)
        return integrate(s, ODE_SUB_DIM, ODE_SUB_SWITCHES, f, g, ctx, t_io, y_io, t_end, max_steps, rhs_unchanged,
                         rhs_autonomous);
    return integrate(s, ODE_DIM, ODE_N_SWITCHES, f, g, ctx, t_io, y_io, t_end, max_steps, rhs_unchanged,
                     rhs_autonomous);
}

const char *ode_invalid(const OdeSolver *s) {
    if (s->dim != 0 && s->dim != ODE_DIM) return "its integrator is not this model's";
    if (s->method != ODE_DOPRI5 && s->method != ODE_ROS34PW2) return "its integrator is not this model's";
    if (s->futile < 0 || s->futile > FUTILE_MAX) return "its integrator memory is not this model's";
    if (s->damping < 0 || s->damping > DAMP_STEPS || s->quadrature_sweeps < 0 || s->quadrature_sweeps > ODE_DIM ||
        (s->dense_quadrature != 0 && s->dense_quadrature != 1))
        return "its integrator memory is not this model's";
    for (int i = 0; i < ODE_DIM; i++)
        if (s->quadrature[i] < 0 || s->quadrature[i] > ODE_DIM) return "its integrator memory is not this model's";
    /* the dimensions of a call and of its Jacobian and last step: all, the subspace's, or 0 (none yet) */
    const int dims[] = {s->jacobian_n, s->ahead_n};
    for (unsigned i = 0; i < sizeof dims / sizeof dims[0]; i++)
        if (dims[i] != 0 && dims[i] != ODE_SUB_DIM && dims[i] != ODE_DIM) return "its integrator is not this model's";
    for (int i = 0; i < ODE_N_SWITCHES; i++)
        if (s->side[i] < -1 || s->side[i] > 1) return "its integrator memory is not this model's";
    /* the factors' indices are used only while w_h is the step's h, but must never index outside */
    if (s->w_n_active < 0 || s->w_n_active > ODE_DIM) return "its integrator memory is not this model's";
    for (int i = 0; i < s->w_n_active; i++)
        if (s->w_pivot[i] < i || s->w_pivot[i] >= s->w_n_active) return "its integrator memory is not this model's";
    for (int i = 0; i < ODE_DIM; i++) {
        if (s->w_active[i] < 0 || s->w_active[i] >= ODE_DIM || s->w_passive[i] < 0 || s->w_passive[i] >= ODE_DIM)
            return "its integrator memory is not this model's";
    }
    const double *scalars[] = {&s->h, &s->err_old, &s->err_old_beta, &s->h_stiff, &s->h_ros_max, &s->h_damp, &s->fsal_t, &s->w_h, &s->t_ahead,
                               &s->dense_t0, &s->dense_h};
    for (unsigned i = 0; i < sizeof scalars / sizeof scalars[0]; i++)
        if (!isfinite(*scalars[i])) return "its integrator memory is not finite";
    for (int i = 0; i < ODE_DIM; i++) {
        if (!isfinite(s->y_ahead[i]) || !isfinite(s->fsal[i]) || !isfinite(s->w_inv_diag[i]))
            return "its integrator memory is not finite";
        for (int j = 0; j < 5; j++)
            if (!isfinite(s->dense[j][i]) || !isfinite(s->q_dense[j][i])) return "its integrator memory is not finite";
        for (int j = 0; j < ODE_DIM; j++)
            if (!isfinite(s->jacobian[i][j]) || !isfinite(s->w_lu[i][j])) return "its integrator memory is not finite";
    }
    if (s->ahead && !(s->dense_h > 0.0)) return "its integrator memory is not finite";
    return NULL;
}

const char *ode_status_message(OdeStatus status) {
    switch (status) {
        case ODE_OK: return "ok";
        case ODE_STEP_TOO_SMALL: return "the integrator step fell below its minimum (the solution diverges)";
        case ODE_NOT_FINITE: return "the model produced a non-finite derivative";
        case ODE_TOO_MANY_STEPS: return "the integrator needed more steps than allowed for this communication step";
    }
    return "unknown integrator status";
}
