/*
 * BallastController: a glider's mission controller as a model of the FMI layers (fmu_model.h), the way
 * a Slocum's own software flies it (docs/mission.md says what was followed and where):
 * - the yo: heavy until target_depth, light until surface_depth, for `cycles` yos (0: no end), the same
 *   inflection logic as harness/schedules.py's DepthSchedule;
 * - a heading autopilot on the rudder: PID on the heading error with the heading rate as the derivative,
 *   a rudder limit and rate limit, deadbands and the hard-over reset of the integral;
 * - waypoints: the course to the next one from the dead-reckoned position (straight for it, Slocum's
 *   homing, or along the line from the previous one, line-of-sight guidance), the heading corrected for
 *   the current estimate, each reached within its radius;
 * - surfacing after yos_per_segment yos or segment_time, the GPS fix (the current estimate from the
 *   difference between the fix and the dead reckoning over the time since the last fix, as Slocum's
 *   m_water_vx/vy), a surface interval, the last fix the origin of the next dead reckoning.
 * At each communication point it reads its inputs, decides, and holds its commands over the step. With no
 * waypoints, heading_hold 0 and yos_per_segment 0 it is the depth controller it was (the rudder stays
 * amidships). Co-simulation only, no FMU state (its modelDescription.xml says so, the layers refuse them).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_model.h"

#define N_WAYPOINTS 16
/* The waypoints' parameters are three runs of N_WAYPOINTS value references. */
typedef char waypoints_are_contiguous[(VR_waypoint_north_16 - VR_waypoint_north_1 == N_WAYPOINTS - 1 &&
                                       VR_waypoint_east_16 - VR_waypoint_east_1 == N_WAYPOINTS - 1 &&
                                       VR_waypoint_radius_16 - VR_waypoint_radius_1 == N_WAYPOINTS - 1) ? 1 : -1];

enum { MODE_SURFACE = 0, MODE_DIVING = 1, MODE_CLIMBING = 2 };
enum { DIVE = 0, CLIMB = 1 };
static const double PI = 3.14159265358979323846;
static const double SPEED_FLOOR = 0.05; /* m/s: the slowest horizontal speed the current correction assumes */

struct Model {
    const FmuHost *host;
    double values[N_VARIABLES];
    double time;
    int mode;
    int completed;       /* yos completed (climbs through surface_depth) */
    int segment_yos;     /* of them, since the last dive from the surface */
    int yo_counted;      /* this climb has passed surface_depth */
    int to_surface;      /* this climb goes on to the surface */
    int finished;        /* the cycles are flown or the last waypoint reached: to the surface, and stay */
    int started;         /* the first step has taken the first fix */
    int waypoint;        /* the waypoint steered to, from 0; waypoint_count when all are reached */
    int surfacings;
    double dive_time;    /* when the segment began (the dive from the surface, or the start) */
    double surfaced_at;  /* when the surface interval began */
    /* the dead reckoning: the last fix, the position through the water then, the current estimate */
    double fix_time, fix[2], water_at_fix[2], current[2], fix_error[2], dr[2];
    /* horizontal speed through the water: this phase's path and time, the last dive's and climb's means */
    double water_last[2], time_last, phase_path, phase_time, mean_speed[2];
    /* the leg steered: where its line starts (the previous waypoint, or the launch fix) */
    double leg_start[2], cross_track;
    /* the heading autopilot */
    double heading_command, rudder, integral, hardover_time;
};

#define LOG_ERROR_MSG(m, ...) fmu_log((m)->host, FMU_ERROR, LOG_ERROR, __VA_ARGS__)
#define LOG_EVENT(m, ...) fmu_log((m)->host, FMU_OK, LOG_ALL, __VA_ARGS__)

static double clamp(double x, double limit) { return x < -limit ? -limit : x > limit ? limit : x; }

/* An angle into (-pi, pi]. */
static double wrap_pi(double angle) {
    double wrapped = fmod(angle, 2.0 * PI);
    if (wrapped > PI) wrapped -= 2.0 * PI;
    if (wrapped <= -PI) wrapped += 2.0 * PI;
    return wrapped;
}

static int waypoint_count(const Model *m) { return (int)m->values[VR_waypoint_count]; }

static int steering(const Model *m) {
    return m->mode != MODE_SURFACE && (waypoint_count(m) > 0 ? m->waypoint < waypoint_count(m)
                                                               : m->values[VR_heading_hold] == 1.0);
}

static void update_outputs(Model *m) {
    double *v = m->values;
    v[VR_ballast_command] = m->mode == MODE_DIVING ? v[VR_heavy_mass] : v[VR_light_mass];
    v[VR_diving] = m->mode == MODE_DIVING;
    v[VR_cycles_completed] = m->completed;
    v[VR_rudder_command] = m->rudder;
    v[VR_mode] = m->mode;
    v[VR_waypoint_index] = waypoint_count(m) > 0 ? m->waypoint + 1 : 0;
    v[VR_heading_command] = steering(m) ? m->heading_command : 0.0;
    v[VR_dr_north] = m->dr[0];
    v[VR_dr_east] = m->dr[1];
    v[VR_current_north_estimate] = m->current[0];
    v[VR_current_east_estimate] = m->current[1];
    v[VR_surfacings] = m->surfacings;
    v[VR_fix_error_north] = m->fix_error[0];
    v[VR_fix_error_east] = m->fix_error[1];
    v[VR_cross_track_error] = steering(m) && waypoint_count(m) > 0 ? m->cross_track : 0.0;
}

/* ------------------------------------------------------------------ navigation */

static int correcting(const Model *m) { return m->values[VR_current_correction] == 1.0; }

/* Where the glider believes it is: the last fix, plus its way through the water since, plus the current
 * estimate over that time (Slocum adds the last segment's depth-averaged current to its dead reckoning). */
static void dead_reckon(Model *m, double t) {
    const double *v = m->values;
    double water[2] = {v[VR_water_north], v[VR_water_east]};
    for (int i = 0; i < 2; i++)
        m->dr[i] = m->fix[i] + (water[i] - m->water_at_fix[i]) + (correcting(m) ? m->current[i] * (t - m->fix_time) : 0.0);
}

/* A GPS fix that starts a dead reckoning. */
static void take_fix(Model *m, double t) {
    const double *v = m->values;
    m->fix[0] = v[VR_gps_north], m->fix[1] = v[VR_gps_east];
    m->water_at_fix[0] = v[VR_water_north], m->water_at_fix[1] = v[VR_water_east];
    m->fix_time = t;
    m->dr[0] = m->fix[0], m->dr[1] = m->fix[1];
}

/* The fix on reaching the surface: what the dead reckoning missed over the time underwater is the current
 * it did not know (Slocum's m_water_vx/vy: the difference between the fixed and the dead-reckoned
 * surfacing position over the time since the dive's fix). */
static void surfacing_fix(Model *m, double t) {
    const double *v = m->values;
    double underwater = t - m->fix_time;
    dead_reckon(m, t);
    m->fix_error[0] = v[VR_gps_north] - m->dr[0];
    m->fix_error[1] = v[VR_gps_east] - m->dr[1];
    if (underwater > 0.0)
        for (int i = 0; i < 2; i++) m->current[i] = (correcting(m) ? m->current[i] : 0.0) + m->fix_error[i] / underwater;
    m->surfacings++;
    LOG_EVENT(m, "t = %g s: fix %d at (%g, %g) m, dead reckoning off by (%g, %g) m; current estimate (%g, %g) m/s",
              t, m->surfacings, v[VR_gps_north], v[VR_gps_east], m->fix_error[0], m->fix_error[1], m->current[0],
              m->current[1]);
    take_fix(m, t);
}

/* The horizontal speed through the water the current correction assumes: the mean of the last dive or climb
 * (as Slocum keeps one for down- and one for up-casts), this phase's own mean until there is one. */
static double speed_estimate(const Model *m) {
    int phase = m->mode == MODE_CLIMBING ? CLIMB : DIVE;
    double s = m->mean_speed[phase] > 0.0 ? m->mean_speed[phase]
                                          : (m->phase_time > 0.0 ? m->phase_path / m->phase_time : 0.0);
    return s > SPEED_FLOOR ? s : SPEED_FLOOR;
}

static void end_phase(Model *m, int phase) {
    if (m->phase_time > 0.0) m->mean_speed[phase] = m->phase_path / m->phase_time;
    m->phase_path = m->phase_time = 0.0;
}

/* The course over ground toward the waypoint, from the dead-reckoned position. Homing (line_of_sight 0, as
 * Slocum steers): its bearing. Line of sight (1, Fossen's lookahead-based guidance): the bearing of the point
 * `lookahead` ahead of the glider's projection on the leg's line, no further than the waypoint, which for a
 * leg of bearing a and a cross-track error e (to starboard) is a + atan(-e / lookahead): the glider turns
 * back onto the line and, on it, follows it. The heading is then turned into the current estimate so that
 * the velocity through the water plus the current points along that course (speed s at heading h:
 * s sin(h - course) + the current's component to starboard of the course = 0), or straight across it if it
 * is the faster. */
static double course_to_waypoint(Model *m) {
    const double *v = m->values;
    double north = v[VR_waypoint_north_1 + m->waypoint], east = v[VR_waypoint_east_1 + m->waypoint];
    double leg_n = north - m->leg_start[0], leg_e = east - m->leg_start[1], length = hypot(leg_n, leg_e);
    double dn = m->dr[0] - m->leg_start[0], de = m->dr[1] - m->leg_start[1];
    double along = 0.0;
    m->cross_track = 0.0;
    if (length > 0.0) {
        along = (dn * leg_n + de * leg_e) / length;
        m->cross_track = (de * leg_n - dn * leg_e) / length;
    }
    double aim_n = north, aim_e = east; /* homing, and line of sight within lookahead of the waypoint */
    if (v[VR_line_of_sight] == 1.0 && length > 0.0 && along + v[VR_lookahead] < length) {
        double ahead = along + v[VR_lookahead];
        aim_n = m->leg_start[0] + ahead * leg_n / length;
        aim_e = m->leg_start[1] + ahead * leg_e / length;
    }
    double course = atan2(aim_e - m->dr[1], aim_n - m->dr[0]);
    if (correcting(m)) {
        double across = -m->current[0] * sin(course) + m->current[1] * cos(course);
        course -= asin(clamp(across / speed_estimate(m), 1.0));
    }
    return course < 0.0 ? course + 2.0 * PI : course;
}

/* Waypoints reached within their radius of the dead-reckoned position (of the fix at the surface). */
static void check_waypoints(Model *m, double t) {
    const double *v = m->values;
    while (m->waypoint < waypoint_count(m)) {
        double dn = v[VR_waypoint_north_1 + m->waypoint] - m->dr[0], de = v[VR_waypoint_east_1 + m->waypoint] - m->dr[1];
        if (hypot(dn, de) > v[VR_waypoint_radius_1 + m->waypoint]) break;
        m->leg_start[0] = v[VR_waypoint_north_1 + m->waypoint], m->leg_start[1] = v[VR_waypoint_east_1 + m->waypoint];
        m->waypoint++;
        LOG_EVENT(m, "t = %g s: waypoint %d reached at (%g, %g) m", t, m->waypoint, m->dr[0], m->dr[1]);
        if (m->waypoint == waypoint_count(m)) m->finished = 1;
    }
}

/* ------------------------------------------------------------------ the yo and the surface */

static void start_climb(Model *m, double t, int to_surface) {
    end_phase(m, DIVE);
    m->mode = MODE_CLIMBING;
    /* a yo is a climb through surface_depth: one that starts above it (a segment ended before the dive got
     * there, or a waypoint at the launch) is none */
    m->yo_counted = m->values[VR_depth] <= m->values[VR_surface_depth];
    m->to_surface = to_surface;
    LOG_EVENT(m, "t = %g s: depth %g m, climbing%s", t, m->values[VR_depth], to_surface ? " to the surface" : "");
}

static int segment_over(const Model *m, double t) {
    double limit = m->values[VR_segment_time];
    return m->finished || (limit > 0.0 && t - m->dive_time >= limit);
}

/* The depth logic, on the inputs at the start of a step. */
static void fly_the_yo(Model *m, double t) {
    const double *v = m->values;
    double depth = v[VR_depth];
    switch (m->mode) {
    case MODE_DIVING:
        if (depth >= v[VR_target_depth] || segment_over(m, t)) start_climb(m, t, segment_over(m, t));
        break;
    case MODE_CLIMBING:
        if (segment_over(m, t)) m->to_surface = 1;
        if (!m->yo_counted && depth <= v[VR_surface_depth]) {
            m->yo_counted = 1;
            m->completed++;
            m->segment_yos++;
            LOG_EVENT(m, "t = %g s: depth %g m, yo %d done", t, depth, m->completed);
            if (v[VR_cycles] > 0 && m->completed >= v[VR_cycles]) m->finished = 1;
            if (m->finished || (v[VR_yos_per_segment] > 0 && m->segment_yos >= v[VR_yos_per_segment])) m->to_surface = 1;
            if (!m->to_surface) {
                end_phase(m, CLIMB);
                m->mode = MODE_DIVING;
                break;
            }
        }
        if (m->to_surface && depth <= v[VR_gps_depth]) {
            end_phase(m, CLIMB);
            m->mode = MODE_SURFACE;
            m->surfaced_at = t;
            surfacing_fix(m, t);
            check_waypoints(m, t); /* on the fix */
        }
        break;
    case MODE_SURFACE:
        if (!m->finished && t - m->surfaced_at >= v[VR_surface_interval]) {
            take_fix(m, t); /* the last fix before the dive starts the next dead reckoning */
            m->mode = MODE_DIVING;
            m->segment_yos = 0;
            m->dive_time = t;
            m->phase_path = m->phase_time = 0.0;
            LOG_EVENT(m, "t = %g s: diving from (%g, %g) m", t, m->fix[0], m->fix[1]);
        }
        break;
    }
}

/* ------------------------------------------------------------------ the heading autopilot */

/* The rudder the autopilot asks for over a step of h: gain times the heading error, igain times its
 * integral, dgain times the heading rate, within rudder_max. The rudder is held while the error and the
 * rate are both within their deadbands; the integral grows only while the command is inside the limit
 * and is reset once the command has been hard over for hardover_holdoff. */
static double autopilot(Model *m, double h) {
    const double *v = m->values;
    double error = wrap_pi(m->heading_command - v[VR_heading]), rate = v[VR_heading_rate];
    if (fabs(error) <= v[VR_heading_deadband] && fabs(rate) <= v[VR_heading_rate_deadband]) {
        m->hardover_time = 0.0;
        return m->rudder;
    }
    double command = v[VR_heading_gain] * error + v[VR_heading_igain] * m->integral + v[VR_heading_dgain] * rate;
    if (fabs(command) >= v[VR_rudder_max]) {
        m->hardover_time += h;
        if (m->hardover_time >= v[VR_hardover_holdoff]) m->integral = 0.0, m->hardover_time = 0.0;
        return clamp(command, v[VR_rudder_max]);
    }
    m->hardover_time = 0.0;
    m->integral += error * h;
    return command;
}

static void steer(Model *m, double h) {
    const double *v = m->values;
    double target = 0.0;
    if (steering(m)) {
        /* the setpoint as a compass heading in [0, 2 pi), as the waypoints' courses are */
        double setpoint = wrap_pi(v[VR_heading_setpoint]);
        m->heading_command = waypoint_count(m) > 0 ? course_to_waypoint(m) : setpoint < 0.0 ? setpoint + 2.0 * PI : setpoint;
        target = autopilot(m, h);
    } else {
        m->integral = m->hardover_time = 0.0;
    }
    double move = v[VR_rudder_speed] * h; /* the fin's rate limit */
    m->rudder += clamp(target - m->rudder, move);
}

/* One communication step from t: read the inputs, decide, hold the commands over the step. */
static void step(Model *m, double t, double h) {
    const double *v = m->values;
    double water[2] = {v[VR_water_north], v[VR_water_east]};
    if (!m->started) { /* the glider starts at the surface: its first fix */
        m->started = 1;
        take_fix(m, t);
        m->leg_start[0] = m->fix[0], m->leg_start[1] = m->fix[1]; /* the first leg's line starts at the launch */
        m->water_last[0] = water[0], m->water_last[1] = water[1];
        m->time_last = t;
    }
    if (m->mode == MODE_SURFACE) { /* the GPS at the surface */
        m->dr[0] = v[VR_gps_north], m->dr[1] = v[VR_gps_east];
    } else {
        m->phase_path += hypot(water[0] - m->water_last[0], water[1] - m->water_last[1]);
        m->phase_time += t - m->time_last;
        dead_reckon(m, t);
    }
    m->water_last[0] = water[0], m->water_last[1] = water[1];
    m->time_last = t;
    check_waypoints(m, t);
    fly_the_yo(m, t);
    steer(m, h);
    update_outputs(m);
    m->time = t + h;
}

/* ------------------------------------------------------------------ the contract */

void model_reset(Model *m) {
    const FmuHost *host = m->host;
    memset(m, 0, sizeof *m);
    m->host = host;
    for (int i = 0; i < N_VARIABLES; i++) m->values[i] = VARIABLES[i].start;
    m->mode = MODE_DIVING;
    m->current[0] = m->values[VR_current_north_start];
    m->current[1] = m->values[VR_current_east_start];
    update_outputs(m);
}

Model *model_new(const FmuHost *host) {
    Model *m = (Model *)calloc(1, sizeof *m);
    if (!m) return NULL;
    m->host = host;
    model_reset(m);
    return m;
}

void model_free(Model *m) { free(m); }

double model_time(const Model *m) { return m->time; }

FmuStatus model_setup_experiment(Model *m, const char *function, int tolerance_defined, double tolerance,
                                 double start_time, int stop_time_defined, double stop_time) {
    (void)tolerance_defined, (void)tolerance, (void)stop_time_defined, (void)stop_time;
    if (!isfinite(start_time)) {
        LOG_ERROR_MSG(m, "%s: startTime must be finite (got %g)", function, start_time);
        return FMU_ERROR;
    }
    m->time = start_time;
    return FMU_OK;
}

static const unsigned WHOLE[] = {VR_cycles, VR_waypoint_count, VR_yos_per_segment};
static const unsigned SWITCHES[] = {VR_heading_hold, VR_current_correction, VR_line_of_sight};

FmuStatus model_exit_initialization(Model *m, const char *function) {
    const double *v = m->values;
    if (!(v[VR_target_depth] > v[VR_surface_depth])) {
        LOG_ERROR_MSG(m, "%s: target_depth %g m must be deeper than surface_depth %g m", function,
                      v[VR_target_depth], v[VR_surface_depth]);
        return FMU_ERROR;
    }
    /* depths a glider reaches: above the surface no climb would ever count a yo or end in a fix */
    if (!(v[VR_surface_depth] >= 0.0) || !(v[VR_gps_depth] >= 0.0)) {
        LOG_ERROR_MSG(m, "%s: surface_depth %g m and gps_depth %g m must be at or below the surface (0 m)", function,
                      v[VR_surface_depth], v[VR_gps_depth]);
        return FMU_ERROR;
    }
    if (!(v[VR_gps_depth] <= v[VR_surface_depth])) {
        LOG_ERROR_MSG(m, "%s: gps_depth %g m must not be deeper than surface_depth %g m (a climb to the surface "
                         "passes surface_depth first)", function, v[VR_gps_depth], v[VR_surface_depth]);
        return FMU_ERROR;
    }
    if (!(v[VR_heavy_mass] > v[VR_light_mass])) {
        LOG_ERROR_MSG(m, "%s: heavy_mass %g kg must be more than light_mass %g kg (the dives' command heavier than "
                         "the climbs')", function, v[VR_heavy_mass], v[VR_light_mass]);
        return FMU_ERROR;
    }
    if (!(v[VR_heading_gain] >= 0.0) || !(v[VR_heading_igain] >= 0.0)) {
        LOG_ERROR_MSG(m, "%s: heading_gain %g and heading_igain %g must not be negative (a negative gain steers away "
                         "from the course)", function, v[VR_heading_gain], v[VR_heading_igain]);
        return FMU_ERROR;
    }
    for (unsigned i = 0; i < sizeof WHOLE / sizeof WHOLE[0]; i++) {
        if (floor(v[WHOLE[i]]) != v[WHOLE[i]]) {
            LOG_ERROR_MSG(m, "%s: %s must be a whole number (got %g)", function, VARIABLES[WHOLE[i]].name, v[WHOLE[i]]);
            return FMU_ERROR;
        }
    }
    for (unsigned i = 0; i < sizeof SWITCHES / sizeof SWITCHES[0]; i++) {
        if (v[SWITCHES[i]] != 0.0 && v[SWITCHES[i]] != 1.0) {
            LOG_ERROR_MSG(m, "%s: %s must be 0 or 1 (got %g)", function, VARIABLES[SWITCHES[i]].name, v[SWITCHES[i]]);
            return FMU_ERROR;
        }
    }
    if (!(v[VR_rudder_speed] > 0.0)) {
        LOG_ERROR_MSG(m, "%s: rudder_speed must be positive (got %g rad/s)", function, v[VR_rudder_speed]);
        return FMU_ERROR;
    }
    if (!(v[VR_lookahead] > 0.0)) {
        LOG_ERROR_MSG(m, "%s: lookahead must be positive (got %g m)", function, v[VR_lookahead]);
        return FMU_ERROR;
    }
    for (int i = 0; i < waypoint_count(m); i++) {
        if (!(v[VR_waypoint_radius_1 + i] > 0.0)) {
            LOG_ERROR_MSG(m, "%s: waypoint_radius_%d must be positive (got %g m)", function, i + 1,
                          v[VR_waypoint_radius_1 + i]);
            return FMU_ERROR;
        }
    }
    m->current[0] = v[VR_current_north_start];
    m->current[1] = v[VR_current_east_start];
    m->dive_time = m->time;
    update_outputs(m);
    return FMU_OK;
}

FmuStatus model_get(Model *m, const char *function, int initializing, const unsigned vr[], size_t n,
                    double value[]) {
    (void)function;
    if (initializing) {
        m->current[0] = m->values[VR_current_north_start];
        m->current[1] = m->values[VR_current_east_start];
        update_outputs(m);
    }
    for (size_t i = 0; i < n; i++) value[i] = m->values[vr[i]];
    return FMU_OK;
}

FmuStatus model_set(Model *m, const char *function, VariablePhase phase, const unsigned vr[], size_t n,
                    const double value[], int keep_rates) {
    (void)keep_rates; /* the controller takes no input rates */
    for (size_t i = 0; i < n; i++) { /* check all first: a rejected call changes nothing */
        const VariableInfo *info = &VARIABLES[vr[i]];
        const char *why = variable_why_not_settable(vr[i], phase);
        if (why) {
            LOG_ERROR_MSG(m, "%s: cannot set %s: %s", function, info->name, why);
            return FMU_ERROR;
        }
        if (!isfinite(value[i]) || value[i] < info->min || value[i] > info->max) {
            LOG_ERROR_MSG(m, "%s: %s = %g is not a finite number in [%g, %g]; the value is not changed", function,
                          info->name, value[i], info->min, info->max);
            return FMU_ERROR;
        }
    }
    for (size_t i = 0; i < n; i++) m->values[vr[i]] = value[i];
    return FMU_OK;
}

FmuStatus model_set_input_rate(Model *m, const char *function, int input, double rate) {
    (void)input, (void)rate;
    LOG_ERROR_MSG(m, "%s: not supported (canInterpolateInputs is false)", function);
    return FMU_ERROR;
}

double model_input_rate(const Model *m, int input) {
    (void)m, (void)input;
    return 0.0;
}

FmuStatus model_do_step(Model *m, const char *function, double t, double h) {
    if (!isfinite(t + h)) {
        LOG_ERROR_MSG(m, "%s: the step from %g s by %g s would end at a time that is not finite", function, t, h);
        return FMU_ERROR;
    }
    Model next = *m; /* the step is taken only if every output comes out finite */
    step(&next, t, h);
    for (int i = 0; i < N_VARIABLES; i++) {
        if (VARIABLES[i].causality == CAUSALITY_OUTPUT && !isfinite(next.values[i])) {
            LOG_ERROR_MSG(m, "%s: %s would be %g after the step from %g s (the inputs or the step are beyond any "
                             "glider's range); the step is not taken", function, VARIABLES[i].name, next.values[i], t);
            return FMU_ERROR;
        }
    }
    *m = next;
    return FMU_OK;
}
