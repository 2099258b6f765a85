"""One validation layer for everything a user can set: FMU parameters (bounds from modelDescription.xml),
ballast commands (within [0, tank_capacity]) and the amount of work a command line may ask for."""

import math
import os
import re

from .errors import UsageError, WorkLimitError
from .fmu import model_description

# Work limits: the communication points of one flight (each is a row of ~200 bytes in memory and about
# 25 us of fmpy calls), unless HARNESS_MAX_STEPS or --max-steps says otherwise.
MAX_STEPS = 2_000_000
MAX_STEPS_ENV = "HARNESS_MAX_STEPS"
MAX_MISSIONS = 10_000  # a sweep of more missions is refused unless --max-missions says otherwise


# A number as people write one: ASCII digits, an optional sign, decimal point and exponent. Python's float()
# takes more (1_000, Arabic-Indic and other Unicode digits, 'inf', 'nan', 'infinity'), which no one means.
PLAIN_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


def parse_number(text):
    """A finite float from text in plain decimal form (12, -0.5, 1e-3, .5), else ValueError saying why.
    The one parser of numbers that users write: the command line, schedule files, --vary, $HARNESS_MAX_STEPS
    (recordings should use it too)."""
    stripped = str(text).strip()
    if not PLAIN_NUMBER.fullmatch(stripped):
        if stripped.lower().lstrip("+-") in ("inf", "infinity", "nan"):
            raise ValueError(f"the value must be finite, got {text!r}")
        raise ValueError(f"{text!r} is not a number in plain decimal form (digits 0-9, a sign, a point, an exponent)")
    value = float(stripped)
    if not math.isfinite(value):
        raise ValueError(f"{text!r} is too large for a number")
    return value


def parse_numbers(text, counts):
    """Comma-separated numbers (each by parse_number), as many as one of counts, else ValueError saying why."""
    values = [parse_number(part) for part in str(text).split(",")]
    if len(values) not in counts:
        words = " or ".join(("one", "two", "three", "four")[n - 1] for n in counts)
        raise ValueError(f"{words} comma-separated numbers, got {text!r}")
    return [v + 0.0 for v in values]


def number(value):
    """A number as the harness prints it in messages: the shortest form that reads back the same (2.5000001,
    not 2.5), 0 rather than -0, no trailing .0."""
    text = repr(float(value) + 0.0)
    return text[:-2] if text.endswith(".0") else text


def parameter_bounds(md=None):
    """{name: (min, max, why)} of every parameter, and of every input a flight holds at a constant value
    (all but ballast_mass, which the schedule commands, and FMI 3.0's input rates, which the flight
    sets): modelDescription.xml's min/max."""
    md = md or model_description()
    bounds = {}
    for v in md.modelVariables:
        held_input = v.causality == "input" and v.name != "ballast_mass" and v.derivative is None
        if not (v.causality == "parameter" or held_input):
            continue
        low = float(v.min) if v.min is not None else -math.inf
        high = float(v.max) if v.max is not None else math.inf
        bounds[v.name] = (low, high, "modelDescription.xml")
    return bounds


def check_parameter(name, value, md=None, option="--param"):
    """value as a float, or UsageError naming the parameter, the bound and where it comes from."""
    bounds = parameter_bounds(md)
    if name not in bounds:
        raise UsageError(f"{option}: unknown parameter {name!r}; the FMU's parameters are: {', '.join(bounds)}")
    if isinstance(value, str):
        try:
            value = parse_number(value)
        except ValueError as error:
            raise UsageError(f"{option} {name}: {error}") from None
    elif isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UsageError(f"{option} {name}: {value!r} is not a number")
    value = float(value) + 0.0
    if not math.isfinite(value):
        raise UsageError(f"{option} {name}: the value must be finite, got {value!r}")
    low, high, why = bounds[name]
    if not low <= value <= high:
        raise UsageError(f"{option} {name}={number(value)} is outside its range [{number(low)}, {number(high)}] ({why})")
    return value


def check_parameters(params, md=None, option="--param"):
    return {name: check_parameter(name, value, md, option) for name, value in params.items()}


def check_command(mass, capacity, where="", remedy="raise --param tank_capacity or lower the command"):
    """A ballast command must fit the tank: the FMU would clamp it and fly something else. remedy: the way
    out in the words of the command that asked (sweep has no --param)."""
    if not (math.isfinite(mass) and 0.0 <= mass <= capacity):
        raise UsageError(f"ballast command {number(mass)} kg{where} is outside [0, tank_capacity = {number(capacity)} "
                         f"kg]: the tank cannot hold it ({remedy})")


STEERING_LIMITS = {"rudder_angle": "rudder_limit", "battery_roll": "battery_roll_limit"}  # command: its limit


def steering_limits(params, md=None):
    """{command: the largest magnitude the FMU flies it at} (rudder_limit, battery_roll_limit: the parameters'
    values in params, else their start values)."""
    md = md or model_description()
    starts = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter" and v.start is not None}
    return {command: float(params.get(limit, starts.get(limit, math.inf))) for command, limit in STEERING_LIMITS.items()}


def check_steering(name, value, limits, where="", said=None):
    """A rudder or battery-roll command must lie within its limit: beyond it the FMU clamps the command (with a
    logged warning, as a servo stops at its end) and would fly something else, so the harness refuses it.
    said: the command as the user gave it (default: name, value in rad and deg)."""
    limit = limits[name]
    if not (math.isfinite(value) and abs(value) <= limit):
        said = said or f"{name} {number(value)} rad ({math.degrees(value):.4g} deg)"
        raise UsageError(f"{said}{where} is beyond "
                         f"+-{STEERING_LIMITS[name]} = {number(limit)} rad ({math.degrees(limit):.4g} deg): the FMU "
                         f"would clamp it and fly something else (lower the command or raise --param "
                         f"{STEERING_LIMITS[name]})")
    return value


def check_with_fmu(params, fmu, option="--param"):
    """The FMU's own verdict on the parameters, before anything flies: a fresh instance is initialized with
    them, so that what the FMU checks beyond modelDescription.xml's bounds (tank_capacity > 0, battery_mass
    < m_h, density_offset > -rho, ...) is refused here, in the FMU's words."""
    from .engine import CoSimulation
    from .errors import FlightError
    instance = CoSimulation(fmu, "check", what="the FMU refuses the parameters")
    try:
        instance.setup(0.0, None, params)
        instance.initialized()
    except FlightError as error:
        said = [line.split(": ", 1)[-1] for line in instance.log if line.startswith("[ERROR]")]
        where = f" ({option})" if params else ""
        raise UsageError(f"the FMU refuses the parameters{where}: {said[-1] if said else error}") from None
    finally:
        instance.close()


def max_steps(override=None):
    if override is not None:
        return int(override)
    text = os.environ.get(MAX_STEPS_ENV)
    if text:
        try:
            value = parse_number(text)
        except ValueError:
            value = None
        if value is None or value < 1 or value != int(value):
            raise UsageError(f"{MAX_STEPS_ENV}={text!r} is not a positive whole number of communication steps")
        return int(value)
    return MAX_STEPS


WORK_REMEDY = f"fewer: a larger --step or a shorter --stop-time; more: --max-steps N or {MAX_STEPS_ENV}=N"


def check_work(points, limit=None, what="communication steps", remedy=None):
    """Refuse a flight of more communication points than the limit, or than memory can hold
    (what="missions": a sweep of more missions than its limit). remedy: the way out in the words of the
    command (WORK_REMEDY: fly's options)."""
    if what == "missions":
        if not points <= limit:
            raise WorkLimitError(f"the sweep asks for {points:,} missions, more than the limit of {limit:,} "
                                 f"(fewer: a smaller --grid or --samples; more: --max-missions N)")
        return
    limit = max_steps(limit)
    if not points <= limit:  # points may be inf (--stop-time 1e308 --step 1e-10)
        how_many = f"{math.ceil(points):,}" if math.isfinite(points) else "infinitely many"
        raise WorkLimitError(f"the flight needs {how_many} communication steps, more than the limit of {limit:,} "
                             f"({remedy or WORK_REMEDY})")
    row_bytes = 360  # per point, measured: fly --stop-time 1980000 peaked at 0.72 GB (the table, the points, the plots)
    try:
        available = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return
    if points * row_bytes > 0.5 * available:
        raise WorkLimitError(f"the flight's {points:.3g} rows need {points * row_bytes / 2**30:.1f} GiB, more than half "
                             f"the memory available ({available / 2**30:.1f} GiB): use a larger --step")
