#!/usr/bin/env python3
"""Generate the C variable table from modelDescription.xml.

modelDescription.xml is the one description of the FMU's variables; the C code
never lists them by hand. This script writes `model_variables.h` with the GUID,
one `VR_<name>` constant per variable, a table of name, causality,
variability, start, min and max indexed by value reference, and the value
references of the continuous states and their derivatives (Model Exchange).

Its <ModelStructure> is generated too, from the variable list and the small rule set DEPENDENCIES
below (which states and inputs each output and derivative is computed from), so that the declared
dependencies cannot drift from the variables: a new output, derivative or input without a rule
stops the generator, and tests/test_dependencies.py checks the file against it and the FMUs
against the rules.

Usage: generate_variables.py MODEL_DESCRIPTION OUTPUT_HEADER
       generate_variables.py --markdown MODEL_DESCRIPTION   (the variable table of docs/variables.md)
       generate_variables.py --model-structure MODEL_DESCRIPTION   (print the generated <ModelStructure>)
       generate_variables.py --write-model-structure MODEL_DESCRIPTION   (rewrite it in the file)
"""
import math
import sys
import xml.etree.ElementTree as ET

import generate_fmi3

CAUSALITIES = ("parameter", "calculatedParameter", "input", "output", "local", "independent")
VARIABILITIES = ("constant", "fixed", "tunable", "discrete", "continuous")


# ------------------------------------------------------------------ the dependency rules
#
# For every output and state derivative: the knowns it is computed from at a communication point
# (continuous states and inputs; FMI 2.0 3.3.1), each with its dependenciesKind: "constant" (a
# constant factor), "fixed" (a factor of fixed parameters), "dependent" (anything else). The
# glider's velocities come from the momenta and the mass properties, and the tank's CM moves at
# the pump flow, which is computed from the command within the step: so everything computed from
# the velocities depends on the input; the positions, pitch, momenta and tank mass are states and
# do not. The pitch battery is the same kind of prescribed internal motion (its offset a state, its
# velocity computed from battery_position within the step), and so is its roll (battery_roll_angle,
# from battery_roll); buoyancy follows density_offset and, near the sea surface, the depth. In three
# dimensions every velocity follows all six momenta (a rolled battery couples the lateral and
# longitudinal blocks of the mass matrix), the rudder acts on the lateral forces, the currents on the
# velocities over ground, and the currents' rates on the momenta's derivatives (through_rates).
# "initial" lists the InitialUnknowns that depend on fewer knowns than all parameters and inputs (the
# default when the list is absent), by name.

_MOMENTA = {name: "dependent" for name in ("momentum_U", "momentum_W", "angular_momentum_CB", "momentum_V",
                                            "angular_momentum_CB_x", "angular_momentum_CB_z")}
# the velocities through the water: the momenta less what the internal motions carry, through the
# mass matrix of the tank's fill and the battery's offset and roll
_VELOCITIES = {**_MOMENTA, "tank_mass": "dependent", "ballast_mass": "dependent",
               "battery_offset": "dependent", "battery_position": "dependent",
               "battery_roll_angle": "dependent", "battery_roll": "dependent"}
_TILT = {"theta": "dependent", "roll": "dependent"}      # the body's attitude to the vertical
_ATTITUDE = {**_TILT, "yaw": "dependent"}
_KINEMATICS = {**_TILT, **_VELOCITIES}
_GROUND = {"yaw": "dependent", **_KINEMATICS}  # the horizontal velocity through the water
_HORIZONTAL = {"current_north": "dependent", "current_east": "dependent", **_GROUND}  # and the current, rotated by heading0
_BUOYANCY = {"z": "dependent", "density_offset": "dependent"}
# The water frame's acceleration (a current's rate) acts on the momenta's derivatives through the
# attitude; FMI 2.0 cannot name an input's rate, so these are declared on the currents (and the yaw
# that rotates them into the body): they move only while a current's rate is set, which FMI 2.0 model
# exchange cannot do. FMI 3.0 declares each current's rate input beside it (generate_fmi3.py).
THROUGH_CURRENT_RATES = {"yaw": "dependent", "current_north": "dependent", "current_east": "dependent",
                         "current_down": "dependent"}

DEPENDENCIES = {
    "Glider": dict(
        states=["x", "z", "theta", "momentum_U", "momentum_W", "angular_momentum_CB", "tank_mass", "battery_offset",
                "y", "roll", "yaw", "momentum_V", "angular_momentum_CB_x", "angular_momentum_CB_z",
                "battery_roll_angle"],
        inputs=["ballast_mass", "battery_position", "density_offset", "rudder_angle", "battery_roll",
                "current_north", "current_east", "current_down"],
        unknowns={
            "x": {"x": "constant"}, "y": {"y": "constant"}, "z": {"z": "constant"},
            "theta": {"theta": "constant"}, "roll": {"roll": "constant"}, "yaw": {"yaw": "constant"},
            "heading": {"yaw": "dependent"},
            "north": {"x": "fixed", "y": "fixed"}, "east": {"x": "fixed", "y": "fixed"},
            # less the water's displacement, the integral of the current inputs up to now: a function of
            # time and of the inputs set before, not of their value at this instant
            "water_north": {"x": "fixed", "y": "fixed"}, "water_east": {"x": "fixed", "y": "fixed"},
            "tank_mass": {"tank_mass": "constant"},
            "U": _VELOCITIES, "W": _VELOCITIES, "Q": _VELOCITIES, "V": _VELOCITIES, "P": _VELOCITIES,
            "R": _VELOCITIES, "speed": _VELOCITIES, "alpha": _VELOCITIES, "side_slip": _VELOCITIES,
            "glide_path_angle": _KINEMATICS,
            "tank_mass_rate": {"tank_mass": "dependent", "ballast_mass": "dependent"},
            "x_CB_tank": {"tank_mass": "fixed"},
            "x_CB_CM": {"tank_mass": "dependent", "battery_offset": "dependent"},
            "y_CB_CM": {"tank_mass": "dependent", "battery_roll_angle": "dependent"},
            "z_CB_CM": {"tank_mass": "dependent", "battery_roll_angle": "dependent"},
            "net_buoyancy": {"tank_mass": "fixed", "z": "dependent", "density_offset": "dependent"},
            "battery_offset": {"battery_offset": "constant"},
            "battery_rate": {"battery_offset": "dependent", "battery_position": "dependent"},
            "battery_roll_angle": {"battery_roll_angle": "constant"},
            "battery_roll_angle_rate": {"battery_roll_angle": "dependent", "battery_roll": "dependent"},
            "displaced_volume": {"z": "dependent"},
            "momentum_x": {**_ATTITUDE, "momentum_U": "dependent", "momentum_W": "dependent", "momentum_V": "dependent"},
            "momentum_y": {**_ATTITUDE, "momentum_U": "dependent", "momentum_W": "dependent", "momentum_V": "dependent"},
            "momentum_z": {**_TILT, "momentum_U": "dependent", "momentum_W": "dependent", "momentum_V": "dependent"},
            "angular_momentum": {"x": "dependent", "z": "dependent", **_ATTITUDE, **_MOMENTA},
            "angular_momentum_x": {"y": "dependent", "z": "dependent", **_ATTITUDE, **_MOMENTA},
            "angular_momentum_z": {"x": "dependent", "y": "dependent", **_ATTITUDE, **_MOMENTA},
            "mechanical_energy": {**_BUOYANCY, **_KINEMATICS},
            "x_rate": _HORIZONTAL, "y_rate": _HORIZONTAL,
            "north_rate": {**_GROUND, "current_north": "dependent"}, "east_rate": {**_GROUND, "current_east": "dependent"},
            "z_rate": {"current_down": "dependent", **_KINEMATICS},
            "roll_rate": _KINEMATICS, "pitch_rate": {"roll": "dependent", **_VELOCITIES}, "turn_rate": _KINEMATICS,
            # the forces: weight and buoyancy (buoyancy acts at the CB: it has no moment about it), the
            # hydrodynamics of the velocities, the rudder's lift (across the flow: along e1 and e3 too when the
            # glider side-slips) and its moments about e1 and e3
            "der_momentum_U": {**_BUOYANCY, "theta": "dependent", **_VELOCITIES, "rudder_angle": "dependent",
                               **THROUGH_CURRENT_RATES},
            "der_momentum_W": {**_BUOYANCY, **_KINEMATICS, "rudder_angle": "dependent", **THROUGH_CURRENT_RATES},
            "der_momentum_V": {**_BUOYANCY, **_KINEMATICS, "rudder_angle": "dependent", **THROUGH_CURRENT_RATES},
            "der_angular_momentum_CB": {**_KINEMATICS, **THROUGH_CURRENT_RATES},
            "der_angular_momentum_CB_x": {**_KINEMATICS, "rudder_angle": "dependent", **THROUGH_CURRENT_RATES},
            "der_angular_momentum_CB_z": {**_KINEMATICS, "rudder_angle": "dependent", **THROUGH_CURRENT_RATES},
            # the integrator's counters change only in fmi2DoStep
            "integrator_steps": {}, "rhs_evaluations": {}, "stiff_steps": {},
        },
        # which declared dependencies act only through a current's rate (see THROUGH_CURRENT_RATES)
        through_rates={name: set(THROUGH_CURRENT_RATES) for name in (
            "der_momentum_U", "der_momentum_W", "der_momentum_V", "der_angular_momentum_CB",
            "der_angular_momentum_CB_x", "der_angular_momentum_CB_z")},
        initial={"x": ["x0"], "y": ["y0"], "z": ["z0"], "theta": ["theta0"], "roll": ["roll0"], "yaw": [],
                 "heading": ["heading0"], "north": ["x0", "y0", "heading0"], "east": ["x0", "y0", "heading0"],
                 "water_north": ["x0", "y0", "heading0"], "water_east": ["x0", "y0", "heading0"],
                 "battery_offset": ["battery_position"], "battery_roll_angle": ["battery_roll", "battery_roll_limit"],
                 "integrator_steps": [], "rhs_evaluations": [], "stiff_steps": []},
    ),
    "BallastController": dict(
        states=[],
        inputs=["depth", "heading", "heading_rate", "water_north", "water_east", "gps_north", "gps_east"],
        # Every output is decided in fmi2DoStep from the inputs at the step's start and held over the
        # step: no output follows an input within a communication point (so no algebraic loop with
        # the glider, whose turn_rate does follow its ballast input). In initialization mode they are
        # the start: diving heavy, the rudder amidships, no fix yet, the estimate its start values.
        unknowns={name: {} for name in ("ballast_command", "diving", "cycles_completed", "rudder_command", "mode",
                                        "waypoint_index", "heading_command", "dr_north", "dr_east",
                                        "current_north_estimate", "current_east_estimate", "surfacings",
                                        "fix_error_north", "fix_error_east", "cross_track_error")},
        initial={"ballast_command": ["heavy_mass", "light_mass", "cycles"], "diving": ["cycles"],
                 "cycles_completed": [], "rudder_command": [], "mode": [], "waypoint_index": ["waypoint_count"],
                 "heading_command": [], "dr_north": [], "dr_east": [], "current_north_estimate": ["current_north_start"],
                 "current_east_estimate": ["current_east_start"], "surfacings": [], "fix_error_north": [],
                 "fix_error_east": [], "cross_track_error": []},
    ),
}


def model_structure(model_description_path):
    """The <ModelStructure> element, as text, from the variable list and DEPENDENCIES."""
    root = ET.parse(model_description_path).getroot()
    model = root.get("modelName")
    if model not in DEPENDENCIES:
        raise SystemExit(f"{model_description_path}: no dependency rules for model {model} in generate_variables.py")
    rules = DEPENDENCIES[model]
    variables = root.find("ModelVariables").findall("ScalarVariable")
    index = {sv.get("name"): i + 1 for i, sv in enumerate(variables)}
    by_name = {sv.get("name"): sv for sv in variables}
    problems = []
    inputs = [sv.get("name") for sv in variables if sv.get("causality") == "input"]
    if sorted(inputs) != sorted(rules["inputs"]):
        problems.append(f"inputs {inputs} are not the declared {rules['inputs']}: say which outputs each one feeds")
    derivative_of = {}
    for sv in variables:
        real = sv.find("Real")
        if real is not None and real.get("derivative") is not None:
            derivative_of[variables[int(real.get("derivative")) - 1].get("name")] = sv.get("name")
    if sorted(derivative_of) != sorted(rules["states"]):
        problems.append(f"the continuous states {sorted(derivative_of)} are not the declared {rules['states']}")
    derivatives = [derivative_of[state] for state in rules["states"] if state in derivative_of]
    outputs = [sv.get("name") for sv in variables if sv.get("causality") == "output"]
    knowns = set(rules["states"]) | set(rules["inputs"])
    for name in outputs + derivatives:
        if name not in rules["unknowns"]:
            problems.append(f"{name} has no declared dependencies: add it to DEPENDENCIES['{model}']['unknowns']")
    for name, deps in rules["unknowns"].items():
        if name not in index:
            problems.append(f"a rule names {name}, which is not a variable")
        for known, kind in deps.items():
            if known not in knowns:
                problems.append(f"{name} depends on {known}, which is not a state or an input")
            if kind not in ("dependent", "constant", "fixed", "tunable", "discrete"):
                problems.append(f"{name}: unknown dependenciesKind {kind}")
    initial_knowns = {sv.get("name") for sv in variables if sv.get("causality") in ("parameter", "input")
                      and sv.get("variability") != "constant"}
    for name, deps in rules.get("initial", {}).items():
        for known in deps:
            if known not in initial_knowns:
                problems.append(f"initial {name} depends on {known}, which is not a parameter or an input")
    if problems:
        raise SystemExit(f"{model_description_path}: " + "; ".join(problems))

    def unknown(name, initial=False):
        if initial:
            deps = rules.get("initial", {}).get(name)
            if deps is None:
                return f'      <Unknown index="{index[name]}"/>'
            ordered = sorted(deps, key=index.get)
            return f'      <Unknown index="{index[name]}" dependencies="{" ".join(str(index[k]) for k in ordered)}"/>'
        deps = rules["unknowns"][name]
        ordered = sorted(deps, key=index.get)
        return (f'      <Unknown index="{index[name]}" dependencies="{" ".join(str(index[k]) for k in ordered)}" '
                f'dependenciesKind="{" ".join(deps[k] for k in ordered)}"/>')

    # InitialUnknowns (FMI 2.0 3.3.1): outputs, and states and derivatives, that are calculated at init.
    initial = sorted({name for name in outputs + derivatives + rules["states"]
                      if by_name[name].get("initial", "calculated" if by_name[name].get("causality") == "output"
                                           else None) in ("calculated", "approx")}, key=index.get)
    lines = ["  <ModelStructure>", "    <Outputs>"]
    lines += [unknown(name) for name in outputs]
    lines += ["    </Outputs>"]
    if derivatives:
        lines += ["    <Derivatives>"] + [unknown(name) for name in derivatives] + ["    </Derivatives>"]
    lines += ["    <InitialUnknowns>"] + [unknown(name, initial=True) for name in initial] + ["    </InitialUnknowns>"]
    lines += ["  </ModelStructure>"]
    return "\n".join(lines) + "\n"


def with_model_structure(model_description_path):
    """The file's text with its <ModelStructure> block replaced by the generated one."""
    text = open(model_description_path).read()
    start, end = text.index("  <ModelStructure>"), text.index("</ModelStructure>") + len("</ModelStructure>\n")
    return text[:start] + model_structure(model_description_path) + text[end:]


def c_double(text, default):
    if text is None:
        return default
    value = float(text)
    if math.isinf(value):
        return "INFINITY" if value > 0 else "-INFINITY"
    return repr(value)


def generate(model_description_path):
    root = ET.parse(model_description_path).getroot()
    if root.get("fmiVersion") != "2.0":
        raise SystemExit(f"{model_description_path}: fmiVersion must be 2.0")
    variables = root.find("ModelVariables").findall("ScalarVariable")
    rows = []
    for expected_vr, sv in enumerate(variables):
        name = sv.get("name")
        vr = int(sv.get("valueReference"))
        if vr != expected_vr:
            raise SystemExit(f"{name}: value references must be 0, 1, 2, ... in document order "
                             f"(got {vr}, expected {expected_vr}) so that the C table is indexed by them")
        if not name.isidentifier():
            raise SystemExit(f"{name}: variable names must be C identifiers")
        real = sv.find("Real")
        if real is None:
            raise SystemExit(f"{name}: only Real variables are supported")
        causality = sv.get("causality", "local")
        variability = sv.get("variability", "continuous")
        if causality not in CAUSALITIES or variability not in VARIABILITIES:
            raise SystemExit(f"{name}: unknown causality {causality} or variability {variability}")
        rows.append(dict(
            name=name, vr=vr, causality=causality, variability=variability,
            start=c_double(real.get("start"), "0.0"),
            min=c_double(real.get("min"), "-INFINITY"),
            max=c_double(real.get("max"), "INFINITY"),
            has_start=real.get("start") is not None,
        ))
    # Continuous states in the order of ModelStructure/Derivatives (the ME state vector).
    derivative_vrs, state_vrs = [], []
    derivatives = root.find("ModelStructure").find("Derivatives")
    for unknown in (derivatives if derivatives is not None else []):
        der = variables[int(unknown.get("index")) - 1]
        derivative_vrs.append(int(der.get("valueReference")))
        state_vrs.append(int(variables[int(der.find("Real").get("derivative")) - 1].get("valueReference")))
    guid = root.get("guid")
    cs = root.find("CoSimulation")
    me = root.find("ModelExchange")
    identifier = cs.get("modelIdentifier")
    input_vrs = [r["vr"] for r in rows if r["causality"] == "input"]

    def flag(element, attribute):
        return int(element is not None and element.get(attribute, "false") == "true")

    out = []
    out.append("/* Generated by fmu_src/generate_variables.py from modelDescription.xml: do not edit. */")
    out.append("#ifndef MODEL_VARIABLES_H")
    out.append("#define MODEL_VARIABLES_H")
    out.append("")
    out.append(f'#define MODEL_IDENTIFIER_STRING "{identifier}"')
    out.append(f'#define MODEL_GUID "{guid}"')
    out.append(f"#define N_VARIABLES {len(rows)}")
    out.append("")
    out.append(f"#define N_MODEL_STATES {len(state_vrs)}")
    out.append(f"#define MODEL_STATE_VRS {{{', '.join(map(str, state_vrs))}}}")
    out.append(f"#define MODEL_DERIVATIVE_VRS {{{', '.join(map(str, derivative_vrs))}}}")
    out.append("")
    out.append("/* What the FMU offers, as its modelDescription.xml declares it (for both interface types). */")
    out.append(f"#define MODEL_HAS_MODEL_EXCHANGE {int(me is not None)}")
    out.append(f"#define MODEL_CAN_GET_AND_SET_STATE {flag(cs, 'canGetAndSetFMUstate')}")
    out.append(f"#define MODEL_CAN_SERIALIZE_STATE {flag(cs, 'canSerializeFMUstate')}")
    out.append(f"#define MODEL_CAN_INTERPOLATE_INPUTS {flag(cs, 'canInterpolateInputs')}")
    out.append(f"#define N_MODEL_INPUTS {len(input_vrs)}")
    out.append(f"#define MODEL_INPUT_VRS {{{', '.join(map(str, input_vrs))}}}")
    out.append("/* Each input's place in MODEL_INPUT_VRS, so that the model need not search for it. */")
    for j, r in enumerate(r for r in rows if r["causality"] == "input"):
        out.append(f"#define INPUT_{r['name']} {j}")
    out.append("/* The value references FMI 3.0 adds (generate_fmi3.py): time, and each input's rate. */")
    out.append(f"#define FMI3_TIME_VR {generate_fmi3.TIME_VR}u")
    out.append(f"#define FMI3_RATE_VR_OFFSET {generate_fmi3.RATE_VR_OFFSET}u")
    out.append("")
    out.append("enum ValueReference {")
    for r in rows:
        out.append(f"    VR_{r['name']} = {r['vr']},")
    out.append("};")
    out.append("")
    out.append("/* X(name, value reference, causality, variability, has start, start, min, max) */")
    out.append("#define MODEL_VARIABLES(X) \\")
    for r in rows:
        cause = "CAUSALITY_" + r["causality"].upper()
        var = "VARIABILITY_" + r["variability"].upper()
        out.append(f"    X({r['name']}, {r['vr']}, {cause}, {var}, {int(r['has_start'])}, "
                   f"{r['start']}, {r['min']}, {r['max']}) \\")
    out.append("")
    out.append("#endif")
    return "\n".join(out) + "\n"


def markdown(model_description_path):
    rows = ["| name | causality | unit | default | description |", "|---|---|---|---|---|"]
    for sv in ET.parse(model_description_path).getroot().find("ModelVariables").findall("ScalarVariable"):
        real = sv.find("Real")
        start = real.get("start")
        rows.append(f"| `{sv.get('name')}` | {sv.get('causality', 'local')} | {real.get('unit', '')} | "
                    f"{start if start is not None else ''} | {sv.get('description', '')} |")
    return "\n".join(rows) + "\n"


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--markdown":
        sys.stdout.write(markdown(sys.argv[2]))
        raise SystemExit(0)
    if len(sys.argv) == 3 and sys.argv[1] == "--model-structure":
        sys.stdout.write(model_structure(sys.argv[2]))
        raise SystemExit(0)
    if len(sys.argv) == 3 and sys.argv[1] == "--write-model-structure":
        text = with_model_structure(sys.argv[2])
        with open(sys.argv[2], "w") as f:
            f.write(text)
        raise SystemExit(0)
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    text = generate(sys.argv[1])
    with open(sys.argv[2], "w") as f:
        f.write(text)
