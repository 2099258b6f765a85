"""Command line of `mission`, registered with harness.cli (its error boundary and its whole-or-nothing output
folder): the mission system flown through the engine, with a route, a current or a current profile. Its
route options are sweep's too (add_route_options, route_options): a sweep flies that waypoint mission."""

from .cli import Subcommand, non_negative_float, positive_float, positive_int, register
from .fmu import BUILDS, REPO
from .validate import number

DESCRIPTION = """\
Fly the mission system (systems/mission.ssp: the glider and its mission controller) through the flight
engine and write track.csv (every second: the glider's position, depth, heading, commands, position through
the water and current; the controller's mode, waypoint, dead reckoning and current estimate), modes.csv,
map.png (the track, the dead reckoning, the waypoints and their radii, the fixes on surfacing and the
current arrows), summary.json (distance, time, yos, speed over ground, waypoint arrival times, the dead
reckoning's error at each surfacing) and mission.ssp (the system with the route bound in).

--waypoints FILE: a CSV with the columns north,east (m) or lat,lon (degrees), and optionally
capture_radius (m); the first row is the launch point, the others the waypoints in order. Without it the
system's own mission flies (three yos, no steering). --guidance homing (default, as Slocum steers) heads for
the next waypoint; line-of-sight follows the line between waypoints (the point --lookahead m ahead on it).
--current N,E: a uniform current in m/s;
--current-profile CSV: depth,north,east rows (depths increasing), interpolated at the glider's depth.
"""

GUIDANCE = ("homing", "line-of-sight")  # the controller's line_of_sight 0 and 1
STEERING = ("guidance", "lookahead", "yos_per_segment", "surface_interval")  # the options of a route


def add_route_options(p):
    """--waypoints, the currents, the guidance and the surfacing: `mission`'s options, and sweep's."""
    p.add_argument("--waypoints", metavar="FILE", help="the route (north,east or lat,lon[,capture_radius] rows; "
                                                      "the first is the launch point)")
    currents = p.add_mutually_exclusive_group()
    currents.add_argument("--current", metavar="N,E", help="a uniform current, m/s north and east")
    currents.add_argument("--current-profile", metavar="CSV", help="the current by depth: depth,north,east rows")
    p.add_argument("--guidance", choices=GUIDANCE,
                   help="homing: steer for the next waypoint (Slocum's, default); line-of-sight: follow the line "
                        "from the previous waypoint to it")
    p.add_argument("--lookahead", type=positive_float, help="m ahead on the line that line-of-sight steers for "
                                                            "(default the controller's, 50)")
    p.add_argument("--yos-per-segment", type=positive_int, help="yos between surfacings for a GPS fix (default 1)")
    p.add_argument("--surface-interval", type=non_negative_float, help="s at the surface after each fix (default "
                                                                       "the controller's, 300)")
    p.add_argument("--stop-time", type=positive_float, help="s; with a route the mission ends after its last "
                                                            "waypoint's surfacing, or here (default 172800)")


def route_options(args, without="give --waypoints FILE"):
    """(route or None, current or None, {stop_time, yos_per_segment, surface_interval, controller}) of the
    route options; a route's options without a route are refused (`without` says what to do instead)."""
    from . import mission
    from .errors import UsageError
    for option in ("waypoints", "current", "current_profile"):  # an empty value is a mistake, not the option left out
        if getattr(args, option) is not None and not getattr(args, option).strip():
            raise UsageError(f"--{option.replace('_', '-')} is given an empty value")
    route = mission.read_waypoints(args.waypoints) if args.waypoints is not None else None
    if args.current_profile is not None:
        current = mission.read_current_profile(args.current_profile)
    else:
        current = mission.parse_current(args.current) if args.current is not None else None
    given = [f"--{name.replace('_', '-')}" for name in STEERING if getattr(args, name) is not None]
    if route is None and given:
        raise UsageError(f"{' and '.join(given)} {'is an option' if len(given) == 1 else 'are options'} of a route: "
                         f"{without}")
    if args.lookahead is not None and args.guidance != "line-of-sight":
        raise UsageError("--lookahead is line-of-sight guidance's: give --guidance line-of-sight too")
    controller = {"line_of_sight": 1} if args.guidance == "line-of-sight" else {}
    if args.lookahead is not None:
        variable = mission.controller_variables()["lookahead"]  # its bound, before anything flies
        if variable.max is not None and args.lookahead > float(variable.max):
            raise UsageError(f"--lookahead {number(args.lookahead)} m is beyond the controller's bound of "
                             f"{number(float(variable.max))} m")
        controller["lookahead"] = args.lookahead
    return route, current, dict(stop_time=args.stop_time, yos_per_segment=args.yos_per_segment or 1,
                                surface_interval=args.surface_interval, controller=controller)


def arguments(p):
    add_route_options(p)
    p.add_argument("--step", type=positive_float, help="communication step, s (default the system's, 1)")
    p.add_argument("--fmi", type=int, choices=sorted(BUILDS), default=2,
                   help="fly systems/mission.ssp (2, default) or its FMI 3.0 twin (3)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar for long missions")


def run(args):
    from . import mission, system
    from .errors import UsageError
    route, current, options = route_options(args)
    if not system.SYSTEMS[args.fmi].exists():
        raise UsageError(f"{system.SYSTEMS[args.fmi]} does not exist: run ./build.sh first")
    flown = mission.fly(route, current, step=args.step, fmi=args.fmi, progress=None if args.no_progress else 100_000,
                        **options)
    info = mission.write(flown, args.output)
    reached = [w for w in info["waypoints"] if w["reached_at"] is not None]
    print(f"{info['duration']:.0f} s, {info['distance_over_ground']:.0f} m over ground "
          f"({info['mean_speed_over_ground']:.3f} m/s), {info['yos']} yos, {info['surfacings']} surfacings, "
          f"{len(reached)} of {len(info['waypoints'])} waypoints reached")
    for fix in info["fixes"]:
        print(f"  surfaced at {fix['time']:.0f} s: dead reckoning {fix['error']:.1f} m off the fix; current "
              f"estimate {fix['estimate'][0]:+.3f} N {fix['estimate'][1]:+.3f} E m/s")
    if len(reached) < len(info["waypoints"]):
        print(f"  the mission did not reach its last waypoint by {info['duration']:.0f} s (--stop-time)")
    print(f"wrote {args.output_target}/track.csv, modes.csv, map.png, summary.json and mission.ssp")
    return 0


register(Subcommand("mission", "fly the mission system: waypoints, currents, surfacing; track, map, summary",
                    arguments, run, output=lambda args: REPO / "out" / "mission", description=DESCRIPTION))
